/* The remedies on a fitted condition: every stage of every equation
 * refitted on all its candidate terms by least squares, ridge (GCV) and
 * truncated SVD (GCV). In the sequential procedure the dynamic stage's
 * responses hold the static terms at their selected values; a method that
 * gives the static terms other values must move the dynamic responses with
 * them, y' = y + H (b_selected - b_method), H the static terms on the
 * dynamic rows (pmm_campaign_fit_held_columns). Then one model per method,
 * ready to sail. */
#include <pmm/campaignfit.h>
#include <pmm/shrink.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const pmm_regress_result *selected_fit(const pmm_fit_stage *s)
{
	return s->final ? s->final : s->sel->step[s->sel->chosen].fit;
}

void pmm_shrink_condition_free(pmm_shrink_condition *s)
{
	if (!s)
		return;
	for (size_t i = 0; i < s->nstage; i++)
		for (int m = 0; m < PMM_SHRINK_METHODS; m++) {
			free(s->stage[i].y[m]);
			pmm_shrink_fit_free(s->stage[i].fit[m]);
		}
	for (int m = 0; m < PMM_SHRINK_METHODS; m++)
		pmm_model_free(s->model[m]);
	free(s);
}

/* The selected model's coefficients on every candidate column (0 where
 * the term was left out or aliased). */
static void selected_full(const pmm_fit_stage *st, double *b)
{
	const pmm_regress_result *fit = selected_fit(st);
	for (size_t j = 0, q = 0; j < st->design->p; j++)
		b[j] = st->chosen[j] ? fit->coef[q++].value : 0.0;
}

static int fit_method(pmm_shrink_stage *S, int m)
{
	const pmm_design *d = S->design;
	int st;
	if (m == PMM_SHRINK_RIDGE)
		st = pmm_shrink_ridge(d->X, S->y[m], d->n, d->p, -1.0, &S->fit[m]);
	else
		st = pmm_shrink_tsvd(d->X, S->y[m], d->n, d->p, m == PMM_SHRINK_OLS ? d->p : 0, &S->fit[m]);
	if (st == PMM_OK && m == PMM_SHRINK_OLS)
		S->fit[m]->method = PMM_SHRINK_OLS;
	if (st == PMM_ENOMEM)
		return st;
	if (st)
		snprintf(S->why[m], sizeof S->why[m], "%s", st == PMM_ESINGULAR ? "rank deficient" : pmm_error_string(st));
	return PMM_OK;
}

/* Responses of stage S for method m: the design's, corrected when the
 * stage holds the static stage T (H on its rows, n x T's p). */
static int responses(pmm_shrink_stage *S, int m, const pmm_fit_stage *T,
		     const pmm_shrink_stage *TS, const double *H)
{
	const pmm_design *d = S->design;
	S->y[m] = malloc((d->n + 1) * sizeof(double));
	if (!S->y[m])
		return PMM_ENOMEM;
	memcpy(S->y[m], d->y, d->n * sizeof(double));
	if (!T)
		return PMM_OK;
	if (!TS->fit[m]) {
		snprintf(S->why[m], sizeof S->why[m], "the static stage's fit failed");
		return PMM_OK;
	}
	size_t q = T->design->p;
	double bs[2 * PMM_FIT_MAX_TERMS];
	selected_full(T, bs);
	for (size_t i = 0; i < d->n; i++)
		for (size_t j = 0; j < q; j++)
			S->y[m][i] += H[i * q + j] * (bs[j] - TS->fit[m]->coef[j]);
	return PMM_OK;
}

static int run_stage(pmm_shrink_condition *s, const pmm_fit_stage *st, const pmm_fit_stage *T,
		     const pmm_shrink_stage *TS, const pmm_run_result *res)
{
	pmm_shrink_stage *S = &s->stage[s->nstage++];
	S->eq = st->eq;
	snprintf(S->name, sizeof S->name, "%s", st->name);
	S->design = st->design;
	S->selected = selected_fit(st);
	S->chosen = st->chosen;
	double *H = NULL;
	if (T) {
		H = malloc((st->design->n * T->design->p + 1) * sizeof *H);
		if (!H)
			return PMM_ENOMEM;
		int rc = pmm_campaign_fit_held_columns(st->design, res, T->design->term, T->design->p, H);
		if (rc) {
			free(H);
			return rc;
		}
	}
	int rc = PMM_OK;
	for (int m = 0; !rc && m < PMM_SHRINK_METHODS; m++) {
		rc = responses(S, m, T, TS, H);
		if (!rc && !S->why[m][0])
			rc = fit_method(S, m);
	}
	free(H);
	return rc;
}

static int build_model(const pmm_campaign_fit *fit, const pmm_fit_condition *fc,
		       pmm_shrink_condition *s, int m)
{
	for (size_t i = 0; i < s->nstage; i++)
		if (!s->stage[i].fit[m])
			return PMM_OK;
	int st = pmm_model_copy_condition(fit->model, fc->model_index, &s->model[m]);
	for (size_t i = 0; !st && i < s->nstage; i++) {
		const pmm_shrink_stage *S = &s->stage[i];
		for (size_t j = 0; !st && j < S->design->p; j++) {
			pmm_coef c = {.term = S->design->term[j], .value = S->fit[m]->coef[j],
				      .se = S->fit[m]->se[j], .t = S->fit[m]->t[j], .source = PMM_SOURCE_FITTED};
			st = pmm_model_set_coef(s->model[m], 0, S->eq, &c);
		}
	}
	return st;
}

int pmm_shrink_condition_run(const pmm_campaign *c, const pmm_campaign_fit *fit, size_t cond,
			     pmm_shrink_condition **out, pmm_error *err)
{
	pmm_error_clear(err);
	if (!c || !fit || !out || cond >= fit->ncond)
		return PMM_EINVAL;
	*out = NULL;
	const pmm_fit_condition *fc = &fit->cond[cond];
	pmm_shrink_condition *s = calloc(1, sizeof *s);
	if (!s)
		return PMM_ENOMEM;
	s->h_T = fc->h_T;
	s->Fn = fc->Fn;
	const pmm_run_result *res = NULL;
	int st = PMM_OK;
	if (fit->cond[cond].nstage[0] > 1 || fit->cond[cond].nstage[1] > 1 || fit->cond[cond].nstage[2] > 1)
		st = (res = pmm_campaign_fit_runs(c, fit, err)) ? PMM_OK : PMM_EINVAL;
	for (int e = 0; !st && e < 3; e++) {
		size_t first = s->nstage;
		for (int g = 0; !st && g < fc->nstage[e]; g++) {
			const pmm_fit_stage *T = g > 0 && !strcmp(fc->stage[e][g].name, "dynamic") ? &fc->stage[e][0] : NULL;
			st = run_stage(s, &fc->stage[e][g], T, T ? &s->stage[first] : NULL, res);
		}
	}
	for (int m = 0; !st && m < PMM_SHRINK_METHODS; m++)
		st = build_model(fit, fc, s, m);
	if (st) {
		pmm_shrink_condition_free(s);
		return st;
	}
	*out = s;
	return PMM_OK;
}
