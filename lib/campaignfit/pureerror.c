/* The repeat runs' pure error beside the regression's residual mean square
 * (pmm/pureerror.h, docs/statistics.md "Repeat runs"): the repeated points
 * and their scatter for the reports, the pure error pooled over a design's
 * rows, and the rule that restates a fit's precision with it where it is
 * the larger estimate. The grouping of runs is lib/repeats.c's. */
#include <pmm/pureerror.h>

#include <pmm/campaignfit.h>
#include <pmm/mode.h>
#include <pmm/repeats.h>

#include <gsl/gsl_cdf.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NO_LABEL ((size_t)-1)

size_t pmm_repeat_labels(const pmm_campaign *c, const pmm_run_result *res, size_t n,
			 const unsigned char *use, size_t *label)
{
	for (size_t k = 0; k < n; k++)
		label[k] = NO_LABEL;
	if (!c || c->nrun == 0)
		return 0;
	size_t *group = malloc(c->nrun * sizeof *group), *where = malloc(c->nrun * sizeof *where);
	unsigned char *want = calloc(c->nrun, 1);
	if (!group || !want || !where) {
		free(group);
		free(want);
		free(where);
		return 0;
	}
	for (size_t i = 0; i < c->nrun; i++)
		where[i] = NO_LABEL;
	for (size_t k = 0; k < n; k++) {
		const pmm_run *r = (!use || use[k]) ? pmm_campaign_find_run(c, res[k].id) : NULL;
		if (r) {
			want[r - c->run] = 1;
			where[r - c->run] = k;
		}
	}
	pmm_repeat_tol tol;
	pmm_repeats_tol_default(&tol);
	size_t ng = pmm_repeats_find(c, &tol, want, group);
	for (size_t i = 0; i < c->nrun; i++) {
		if (where[i] == NO_LABEL)
			continue;
		int repeated = group[i] != i;
		for (size_t j = i + 1; !repeated && j < c->nrun; j++)
			repeated = group[j] == i;
		if (repeated)
			label[where[i]] = group[i];
	}
	free(group);
	free(want);
	free(where);
	return ng;
}

/* The response of component comp (0 mean, 1 in, 2 out) of force k. */
static double component(const pmm_run_result *r, int comp, int k)
{
	const pmm_component *c = k == 0 ? &r->X : k == 1 ? &r->Y : &r->N;
	return comp == 0 ? c->mean : comp == 1 ? c->in : c->out;
}

int pmm_repeat_points(const pmm_run_result *res, size_t n, const size_t *label, pmm_repeat_set **out)
{
	if (!out || (n && (!res || !label)))
		return PMM_EINVAL;
	*out = NULL;
	pmm_repeat_set *s = calloc(1, sizeof *s);
	if (!s || !(s->point = calloc(n ? n : 1, sizeof *s->point)) || !(s->runs = malloc((n ? n : 1) * sizeof *s->runs))) {
		pmm_repeat_set_free(s);
		return PMM_ENOMEM;
	}
	size_t used = 0;
	for (size_t k = 0; k < n; k++) {
		if (label[k] == NO_LABEL)
			continue;
		size_t first = 0;
		while (first < k && label[first] != label[k])
			first++;
		if (first < k)
			continue;  /* counted with its point */
		pmm_repeat_point *p = &s->point[s->npoint];
		size_t *run = s->runs + used;
		for (size_t j = k; j < n; j++)
			if (label[j] == label[k])
				run[p->nrun++] = j;
		if (p->nrun < 2)
			continue;
		p->run = run;
		used += p->nrun;
		p->ncomp = pmm_mode_is_dynamic(res[k].mode) ? 3 : 1;
		p->dof = (double)(p->nrun - 1);
		for (int c = 0; c < p->ncomp; c++)
			for (int f = 0; f < 3; f++) {
				double m = 0, ss = 0;
				for (size_t j = 0; j < p->nrun; j++)
					m += component(&res[run[j]], c, f);
				m /= (double)p->nrun;
				for (size_t j = 0; j < p->nrun; j++) {
					double d = component(&res[run[j]], c, f) - m;
					ss += d * d;
				}
				p->mean[c][f] = m;
				p->sd[c][f] = sqrt(ss / p->dof);
			}
		s->dof += p->dof;
		s->npoint++;
	}
	*out = s;
	return PMM_OK;
}

void pmm_repeat_set_free(pmm_repeat_set *s)
{
	if (!s)
		return;
	free(s->point);
	free(s->runs);
	free(s);
}

static int same_point(const pmm_design *d, const size_t *label, size_t a, size_t b)
{
	const pmm_row_info *x = &d->row[a], *y = &d->row[b];
	return label[x->run] == label[y->run] && x->kind == y->kind && x->harmonic == y->harmonic;
}

int pmm_pure_error_rows(const pmm_design *d, const size_t *label, pmm_pure_error *pe)
{
	if (!d || !label || !pe)
		return PMM_EINVAL;
	memset(pe, 0, sizeof *pe);
	pe->var = pe->resid_var = pe->resid_dof = NAN;
	unsigned char *done = calloc(d->n ? d->n : 1, 1);
	if (!done)
		return PMM_ENOMEM;
	for (size_t i = 0; i < d->n; i++) {
		if (done[i] || d->row[i].kind == 't' || label[d->row[i].run] == NO_LABEL)
			continue;
		double m = 0;
		size_t cnt = 0;
		for (size_t j = i; j < d->n; j++)
			if (!done[j] && same_point(d, label, i, j)) {
				m += d->y[j];
				cnt++;
			}
		m /= (double)cnt;
		double ss = 0;
		for (size_t j = i; j < d->n; j++)
			if (!done[j] && same_point(d, label, i, j)) {
				ss += (d->y[j] - m) * (d->y[j] - m);
				done[j] = 1;
			}
		if (cnt < 2)
			continue;
		pe->ss += ss;
		pe->dof += (double)(cnt - 1);
		pe->npoint += d->row[i].kind == 'm';
	}
	free(done);
	if (pe->dof > 0)
		pe->var = pe->ss / pe->dof;
	return PMM_OK;
}

int pmm_pure_error_apply(pmm_regress_result *fit, pmm_pure_error *pe)
{
	pe->used = 0;
	if (!fit || fit->saturated || !(fit->df_resid > 0)) {
		pe->resid_var = pe->resid_dof = NAN;
		return 0;
	}
	pe->resid_var = fit->s * fit->s;
	pe->resid_dof = (double)fit->df_resid;
	if (!(pe->dof > 0) || !(pe->var > pe->resid_var))
		return 0;
	pe->used = 1;
	const double nu = pe->dof, scale = sqrt(pe->var) / fit->s;
	fit->t_crit = gsl_cdf_tdist_Qinv(fit->alpha / 2, nu);
	for (size_t j = 0; j < fit->ncol; j++) {
		pmm_regress_coef *c = &fit->coef[j];
		if (c->aliased || !isfinite(c->se))
			continue;
		/* s = 0 (an exact fit) has scale infinite: the SEs come from s_pe alone */
		c->se = fit->s > 0 ? c->se * scale
				   : sqrt(pe->var * fmax(fit->cov_unscaled[j * fit->ncol + j], 0));
		c->t = c->se > 0 ? c->value / c->se : (c->value == 0 ? 0 : copysign(INFINITY, c->value));
		c->p_value = isinf(c->t) ? 0 : 2 * gsl_cdf_tdist_Q(fabs(c->t), nu);
		c->ci_low = c->value - fit->t_crit * c->se;
		c->ci_high = c->value + fit->t_crit * c->se;
	}
	fit->f_df2 = nu;
	if (fit->df_model > 0) {
		fit->f = (fit->mss / fit->f_df1) / pe->var;
		fit->f_p = gsl_cdf_fdist_Q(fit->f, fit->f_df1, nu);
		fit->f_crit = gsl_cdf_fdist_Qinv(fit->alpha, fit->f_df1, nu);
	}
	return 1;
}

int pmm_campaign_fit_pure_error(const pmm_campaign *c, const pmm_run_result *res, pmm_campaign_fit *f)
{
	const size_t n = c->nrun;
	size_t *label = malloc((n ? n : 1) * sizeof *label);
	unsigned char *use = malloc(n ? n : 1);
	if (!label || !use) {
		free(label);
		free(use);
		return PMM_ENOMEM;
	}
	int st = PMM_OK;
	for (size_t k = 0; st == PMM_OK && k < f->ncond; k++) {
		pmm_fit_condition *fc = &f->cond[k];
		for (size_t i = 0; i < n; i++)
			use[i] = !res[i].flags && pmm_condition_has_run(&res[i], fc->h_T, fc->Fn);
		size_t ng = pmm_repeat_labels(c, res, n, use, label);
		for (int e = 0; st == PMM_OK && e < 3; e++)
			for (int s = 0; st == PMM_OK && s < fc->nstage[e]; s++) {
				pmm_fit_stage *sg = &fc->stage[e][s];
				if (ng == 0 || !sg->design || !sg->sel) {
					memset(&sg->pe, 0, sizeof sg->pe);
					sg->pe.var = sg->pe.resid_var = sg->pe.resid_dof = NAN;
					continue;
				}
				st = pmm_pure_error_rows(sg->design, label, &sg->pe);
				if (st != PMM_OK)
					break;
				pmm_pure_error pe = sg->pe;
				pmm_pure_error_apply(sg->sel->step[sg->sel->chosen].fit, &sg->pe);
				if (sg->final)  /* the joint stage's sparse solve of the same model */
					pmm_pure_error_apply(sg->final, &pe);
			}
	}
	free(label);
	free(use);
	return st;
}
