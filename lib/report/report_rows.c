/* The rows of a fit as data: the design, the response and the regression
 * diagnostics of each row (fitted value, residual, leverage, studentized
 * residual, Cook's distance), so that a fit can be checked or redone
 * elsewhere (and by pmm fit --table). */
#include <pmm/report.h>

#include <math.h>
#include <string.h>

static const char *row_kind(const pmm_row_info *ri, const pmm_run_result *r)
{
	switch (ri->kind) {
	case 'c': return "cos";
	case 's': return "sin";
	case 't': return "time";
	default: return !r ? "row" : pmm_mode_is_dynamic(r->mode) ? "mean" : "steady";
	}
}

static void real_field(FILE *f, double v)
{
	fputc(',', f);
	pmm_number_put(f, v);
}

int pmm_report_rows(FILE *f, const pmm_design *d, const pmm_regress_result *fit,
		    const pmm_run_result *res, const char *const *cols, size_t ncols,
		    const pmm_report_opts *o)
{
	if (!f || !d || !o || (fit && fit->n != d->n))
		return PMM_EINVAL;
	if (!cols) {
		cols = (const char *const *)d->name;
		ncols = d->p;
	}
	const int keys = o->key_names && o->key_names[0];
	if (!o->no_header) {
		if (keys)
			fprintf(f, "%s,", o->key_names);
		fputs("run,mode,row_kind,harmonic,t_s", f);
		for (size_t j = 0; j < ncols; j++) {
			fputc(',', f);
			pmm_number_put_field(f, cols[j]);
		}
		fputs(",response,weight,fitted,residual,leverage,studentized_residual,cooks_distance\n", f);
	}
	for (size_t i = 0; i < d->n; i++) {
		const pmm_row_info *ri = &d->row[i];
		const pmm_run_result *r = res && ri->run >= 0 ? &res[ri->run] : NULL;
		if (keys)
			fprintf(f, "%s,", o->key_values);
		if (r) {
			pmm_number_put_field(f, r->id);
			fprintf(f, ",%c,", r->mode);
		} else {
			fprintf(f, "%d,,", ri->run + 1);
		}
		fputs(row_kind(ri, r), f);
		fputc(',', f);
		if (ri->kind == 'c' || ri->kind == 's')
			fprintf(f, "%d", ri->harmonic);
		real_field(f, ri->kind == 't' ? ri->t : NAN);
		for (size_t j = 0; j < ncols; j++) {
			size_t k = 0;
			while (k < d->p && strcmp(d->name[k], cols[j]))
				k++;
			real_field(f, k < d->p ? d->X[i * d->p + k] : NAN);
		}
		real_field(f, d->y[i]);
		real_field(f, 1.0);
		double fv = NAN, e = NAN, h = NAN, rs = NAN, cd = NAN;
		if (fit && fit->fitted && fit->resid) {
			fv = fit->fitted[i];
			e = fit->resid[i];
			if (fit->leverage)
				h = fit->leverage[i];
			if (isfinite(h) && h < 1 && isfinite(fit->s) && fit->s > 0) {
				rs = e / (fit->s * sqrt(1 - h));
				cd = rs * rs * h / ((double)fit->rank * (1 - h));
			}
		}
		real_field(f, fv);
		real_field(f, e);
		real_field(f, h);
		real_field(f, rs);
		real_field(f, cd);
		fputc('\n', f);
	}
	return ferror(f) ? PMM_EIO : PMM_OK;
}
