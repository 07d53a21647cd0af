/* pmm fit's report of repeat runs (tools/fit_repeats.h): the repeated test
 * points and their scatter, and the rule's verdict per fit (pmm/pureerror.h,
 * docs/statistics.md "Repeat runs"). */
#include "fit_repeats.h"

#include <pmm/mode.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)

/* The point's set state, for people. */
static void state_text(const pmm_run_result *r, char *buf, size_t size)
{
	if (!pmm_mode_is_dynamic(r->mode))
		snprintf(buf, size, "beta %.3g deg, delta %.3g deg, eta %.3g", r->beta / DEG, r->delta / DEG, r->eta);
	else
		snprintf(buf, size, "v'a %.3g, r'a %.3g, omega' %.3g, beta %.3g deg, eta %.3g", r->v_amp, r->r_amp,
			 r->omega_prime, r->beta / DEG, r->eta);
}

int pmm_fit_print_repeats(FILE *f, const pmm_campaign *c, const pmm_run_result *res, size_t n,
			  const size_t *label, int md, const char *title)
{
	pmm_repeat_set *s = NULL;
	int st = pmm_repeat_points(res, n, label, &s);
	if (st != PMM_OK)
		return st;
	if (s->npoint == 0) {
		pmm_repeat_set_free(s);
		return PMM_OK;
	}
	static const char *const comp[3] = {"mean", "in", "out"};
	fprintf(f, md ? "**%s: repeat runs** (docs/statistics.md, \"Repeat runs\"): %zu repeated test points, "
			"pure-error dof %g; X', Y', N' x 1e5, sd over the point's runs\n\n"
		      : "%s: repeat runs (docs/statistics.md, \"Repeat runs\"): %zu repeated test points, pure-error "
			"dof %g; X', Y', N' x 1e5, sd over the point's runs\n",
		title, s->npoint, s->dof);
	if (md)
		fprintf(f, "| point | mode | state | runs | component | X' | sd X' | Y' | sd Y' | N' | sd N' | dof |\n"
			   "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
	else
		fprintf(f, "%6s %-5s %-10s %11s %9s %11s %9s %11s %9s %4s  %s\n", "point", "mode", "component", "X'",
			"sd X'", "Y'", "sd Y'", "N'", "sd N'", "dof", "state; runs");
	for (size_t i = 0; i < s->npoint; i++) {
		const pmm_repeat_point *p = &s->point[i];
		const pmm_run_result *r0 = &res[p->run[0]];
		char state[160], runs[400];
		state_text(r0, state, sizeof state);
		size_t len = 0;
		runs[0] = '\0';
		const pmm_run *cr = c && p->run[0] < c->nrun ? &c->run[p->run[0]] : NULL;
		if (cr && cr->repeat[0] && !strcmp(cr->id, r0->id)) { /* marked in the runs list */
			int k = snprintf(runs, sizeof runs, "repeat '%s': ", cr->repeat);
			len = k > 0 ? (size_t)k : 0;
		}
		for (size_t j = 0; j < p->nrun && len < sizeof runs; j++) {
			int k = snprintf(runs + len, sizeof runs - len, "%s%s", j ? " " : "", res[p->run[j]].id);
			len += k > 0 ? (size_t)k : 0;
		}
		for (int q = 0; q < p->ncomp; q++) {
			const double *m = p->mean[q], *sd = p->sd[q];
			if (md)
				fprintf(f, "| %zu | %c | %s | %s | %s | %.5g | %.3g | %.5g | %.3g | %.5g | %.3g | %g |\n", i + 1,
					r0->mode, state, runs, comp[q], 1e5 * m[0], 1e5 * sd[0], 1e5 * m[1], 1e5 * sd[1],
					1e5 * m[2], 1e5 * sd[2], p->dof);
			else
				fprintf(f, "%6zu %-5c %-10s %11.5g %9.3g %11.5g %9.3g %11.5g %9.3g %4g  %s; %s\n", i + 1,
					r0->mode, comp[q], 1e5 * m[0], 1e5 * sd[0], 1e5 * m[1], 1e5 * sd[1], 1e5 * m[2],
					1e5 * sd[2], p->dof, state, runs);
		}
	}
	fprintf(f, "\n");
	pmm_repeat_set_free(s);
	return PMM_OK;
}

void pmm_fit_print_precision(FILE *f, const char *what, const pmm_pure_error *pe, int md)
{
	if (!(pe->dof > 0))
		return;
	if (isnan(pe->resid_var)) {
		fprintf(f, "%sprecision, %s: pure-error variance %.4g on %g dof; the fit has no residual degrees of "
			   "freedom to compare it with%s\n", md ? "- " : "", what, pe->var, pe->dof, md ? "" : "");
		return;
	}
	if (pe->used)
		fprintf(f, "%sprecision, %s: the repeats' pure-error variance %.4g on %g dof exceeds the residual "
			   "mean square %.4g on %g dof: its SE, t, F, tT and FT use the pure error (%g dof)\n",
			md ? "- " : "", what, pe->var, pe->dof, pe->resid_var, pe->resid_dof, pe->dof);
	else
		fprintf(f, "%sprecision, %s: the residual mean square %.4g on %g dof is at least the repeats' "
			   "pure-error variance %.4g on %g dof: the regression's estimate is kept\n",
			md ? "- " : "", what, pe->resid_var, pe->resid_dof, pe->var, pe->dof);
}

int pmm_fit_print_campaign_repeats(FILE *out, const pmm_campaign *c, const pmm_campaign_fit *f, int md)
{
	const size_t n = f->nrun;
	size_t *label = malloc((n ? n : 1) * sizeof *label);
	unsigned char *use = malloc(n ? n : 1);
	int st = label && use ? PMM_OK : PMM_ENOMEM;
	for (size_t k = 0; st == PMM_OK && k < f->ncond; k++) {
		const pmm_fit_condition *fc = &f->cond[k];
		for (size_t i = 0; i < n; i++)
			use[i] = !f->run[i].flags && pmm_condition_has_run(&f->run[i], fc->h_T, fc->Fn);
		if (pmm_repeat_labels(c, f->run, n, use, label) == 0)
			continue;
		const char *title = fc->label;
		st = pmm_fit_print_repeats(out, c, f->run, n, label, md, title);
		for (int e = 0; st == PMM_OK && e < 3; e++)
			for (int s = 0; s < fc->nstage[e]; s++) {
				char what[sizeof fc->label + 80];
				snprintf(what, sizeof what, "%s, equation %c, %s stage", title, "XYN"[e], fc->stage[e][s].name);
				pmm_fit_print_precision(out, what, &fc->stage[e][s].pe, md);
			}
		fprintf(out, "\n");
	}
	free(label);
	free(use);
	return st;
}
