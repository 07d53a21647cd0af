/* The whole-campaign fit: every equation of every condition, sequentially
 * (static modes first, their terms then held fixed for the dynamic modes) or
 * jointly (one stacked design per condition, solved by the sparse path), and
 * the model file that results. */
#include <pmm/condition.h>
#include <pmm/mode.h>
#include <pmm/campaignfit.h>
#include <pmm/structure.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void pmm_campaign_fit_default(pmm_campaign_fit_opts *o)
{
	memset(o, 0, sizeof *o);
	o->procedure = PMM_FIT_SEQUENTIAL;
	pmm_select_default(&o->sel);
	o->K[PMM_EQ_X] = 2;  /* X oscillates at 2w in sway and yaw */
	o->K[PMM_EQ_Y] = 3;  /* cubic terms reach 3w */
	o->K[PMM_EQ_N] = 3;
	o->nthreads = 1;
}

static void stage_free(pmm_fit_stage *s)
{
	pmm_design_free(s->design);
	pmm_select_result_free(s->sel);
	pmm_regress_result_free(s->final);
	free(s->chosen);
	memset(s, 0, sizeof *s);
}

void pmm_campaign_fit_free(pmm_campaign_fit *f)
{
	if (!f)
		return;
	for (size_t k = 0; k < f->ncond; k++)
		for (int e = 0; e < 3; e++)
			for (int s = 0; s < f->cond[k].nstage[e]; s++)
				stage_free(&f->cond[k].stage[e][s]);
	free(f->cond);
	free(f->left);
	free(f->run);
	pmm_model_free(f->model);
	free(f);
}

/* Static terms: no acceleration, no yaw rate, no surge perturbation: what
 * modes A, B and G can identify; with rotating-arm runs (turn, mode H) the
 * steady terms in r too. */
static int is_static_term(const pmm_term *t, int turn)
{
	return (turn || (t->e[PMM_F_R] == 0 && t->e[PMM_F_AR] == 0)) && t->e[PMM_F_U] == 0 &&
	       t->e[PMM_F_AU] == 0 && pmm_term_accel_degree(t) == 0;
}

struct ctx {
	const pmm_campaign *c;
	const pmm_campaign_fit_opts *o;
	const pmm_run_result *res;
	size_t nres;
	pmm_error *err;
	const pmm_run_result *member; /* a refit: whose flags and condition decide the rows (NULL: res) */
};

/* Adds the rows of the condition's runs of the given kinds to d: harmonic
 * rows with the equation's K (pmm_design_add_runs, as pmm fit). */
static int add_rows(const struct ctx *x, pmm_design *d, const pmm_fit_condition *fc, int steady,
		    int dynamic)
{
	pmm_rows_opts ro;
	pmm_design_rows_default(&ro);
	ro.K = x->o->K[d->eq];
	ro.steady = steady;
	ro.dynamic = dynamic;
	ro.member = x->member;
	return pmm_design_add_runs(d, x->c, x->res, x->nres, fc->h_T, fc->Fn, &ro, NULL, NULL, x->err);
}

static const char *eq_name(int eq)
{
	return eq == PMM_EQ_X ? "X" : eq == PMM_EQ_Y ? "Y" : "N";
}

/* run_stage's answer for a stage with no more rows than candidate terms:
 * the data cannot determine it, and its equation is left out with a note. */
#define STAGE_UNDETERMINED 1

/* Selects and fits one stage; fills final and chosen. */
static int run_stage(const struct ctx *x, pmm_fit_stage *s, const pmm_fit_condition *fc, int sparse)
{
	pmm_design *d = s->design;
	if (d->n <= d->p)
		return STAGE_UNDETERMINED;
	pmm_select_opts so = x->o->sel;
	so.intercept_col = pmm_design_intercept(d);
	pmm_error e = {0};
	int st = pmm_select(d, &so, &s->sel, &e);
	if (st != PMM_OK && !(st == PMM_ESINGULAR && s->sel))
		return pmm_error_set(x->err, st, x->c->path, 0, 0, "condition %s, equation %s, %s stage: %s",
				     fc->label, eq_name(s->eq), s->name, e.text);
	if (st == PMM_ESINGULAR) {
		char buf[400];
		pmm_regress_aliased_text(s->sel->step[0].fit, buf, sizeof buf);
		return pmm_error_set(x->err, PMM_ESINGULAR, x->c->path, 0, 0,
				     "condition %s, equation %s, %s stage: collinear terms: %s", fc->label,
				     eq_name(s->eq), s->name, buf);
	}
	const pmm_select_step *ch = &s->sel->step[s->sel->chosen];
	s->chosen = malloc(d->p);
	if (!s->chosen)
		return PMM_ENOMEM;
	memcpy(s->chosen, ch->in, d->p);
	if (!sparse || ch->k == 0)
		return PMM_OK;
	/* the joint fit's chosen model, solved again by the sparse path */
	double *X = malloc(d->n * ch->k * sizeof *X);
	const char **names = malloc(ch->k * sizeof *names);
	if (!X || !names) {
		free(X);
		free(names);
		return PMM_ENOMEM;
	}
	size_t q = 0;
	for (size_t j = 0; j < d->p; j++) {
		if (!ch->in[j])
			continue;
		names[q] = d->name[j];
		for (size_t i = 0; i < d->n; i++)
			X[i * ch->k + q] = d->X[i * d->p + j];
		q++;
	}
	pmm_regress_csc *A = NULL;
	st = pmm_regress_csc_from_dense(X, d->n, ch->k, &A);
	if (st == PMM_OK) {
		pmm_regress_input in = {.n = d->n, .p = ch->k, .A = A, .y = d->y, .names = names,
					.alpha = so.alpha};
		for (size_t j = 0, k = 0; j < d->p; j++)
			if (ch->in[j]) {
				if ((int)j == so.intercept_col) {
					in.has_intercept = 1;
					in.intercept_col = k;
				}
				k++;
			}
		st = pmm_regress_sparse(&in, &s->final, &e);
		if (st != PMM_OK)
			st = pmm_error_set(x->err, st, x->c->path, 0, 0, "condition %s, equation %s, joint sparse "
					   "fit: %s", fc->label, eq_name(s->eq), e.text);
	}
	pmm_regress_csc_free(A);
	free(X);
	free(names);
	return st;
}

static const pmm_regress_result *stage_fit(const pmm_fit_stage *s)
{
	return s->final ? s->final : s->sel->step[s->sel->chosen].fit;
}

const pmm_regress_result *pmm_campaign_fit_stage_result(const pmm_fit_stage *s)
{
	return s ? stage_fit(s) : NULL;
}

/* The dynamic stage's design: the dynamic candidate terms on the dynamic
 * rows, with the contribution of the chosen static terms (held fixed at
 * their static-stage values) subtracted from each response. */
static int dynamic_design_held(const struct ctx *x, const pmm_fit_condition *fc, int eq,
			       const pmm_term *dterms, size_t nd, const pmm_term *held, const double *b,
			       size_t k, pmm_design **out);

/* The design of full's columns k.. with the first k columns, held at b,
 * subtracted from the responses. */
static int subtract_held(const pmm_design *full, size_t k, const double *b, pmm_design **out)
{
	pmm_design *d = pmm_design_new(full->eq, full->term + k, full->p - k);
	int rc = d ? PMM_OK : PMM_ENOMEM;
	for (size_t i = 0; rc == PMM_OK && i < full->n; i++) {
		const double *row = full->X + i * full->p;
		double y = full->y[i];
		for (size_t j = 0; j < k; j++)
			y -= b[j] * row[j];
		rc = pmm_design_add_row(d, row + k, y, full->row[i]);
	}
	if (rc != PMM_OK) {
		pmm_design_free(d);
		return rc;
	}
	*out = d;
	return PMM_OK;
}

static int dynamic_design(const struct ctx *x, const pmm_fit_condition *fc, int eq,
			  const pmm_term *dterms, size_t nd, const pmm_fit_stage *st, pmm_design **out)
{
	pmm_term terms[PMM_FIT_MAX_TERMS];
	double b[PMM_FIT_MAX_TERMS];
	size_t k = 0;
	if (st) {
		const pmm_regress_result *fit = stage_fit(st);
		for (size_t j = 0, idx = 0; j < st->design->p; j++) {
			if (!st->chosen[j])
				continue;
			terms[k] = st->design->term[j];
			b[k++] = fit->coef[idx++].value;
		}
	}
	return dynamic_design_held(x, fc, eq, dterms, nd, terms, b, k, out);
}

/* The dynamic design with the terms held[0..k) at b[0..k) subtracted. */
static int dynamic_design_held(const struct ctx *x, const pmm_fit_condition *fc, int eq,
			       const pmm_term *dterms, size_t nd, const pmm_term *held, const double *b,
			       size_t k, pmm_design **out)
{
	pmm_term terms[2 * PMM_FIT_MAX_TERMS];
	memcpy(terms, held, k * sizeof *held);
	memcpy(terms + k, dterms, nd * sizeof *dterms);
	pmm_design *full = pmm_design_new(eq, terms, k + nd);
	int rc = full ? add_rows(x, full, fc, 0, 1) : PMM_ENOMEM;
	if (rc == PMM_OK)
		rc = subtract_held(full, k, b, out);
	pmm_design_free(full);
	return rc;
}

/* Multiplies row i of d (its terms and its response) by w. */
static void scale_row(pmm_design *d, size_t i, double w)
{
	for (size_t j = 0; j < d->p; j++)
		d->X[i * d->p + j] *= w;
	d->y[i] *= w;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* Weights the rows of a joint design by the inverse standard error of their
 * response: steady means and harmonic components of different runs and modes
 * have different scatter, and an unweighted pool would judge every term by
 * the noisiest kind of row. Weights are relative to the median standard
 * error, so the coefficients are unchanged in scale and STD stays in force
 * units of a typical row; errors below 1e-3 of the median are floored there
 * (a noiseless campaign would otherwise get arbitrary weights). */
static int weight_rows(pmm_design *d)
{
	if (d->n == 0)
		return PMM_OK;
	double *se = malloc(d->n * sizeof *se);
	if (!se)
		return PMM_ENOMEM;
	size_t m = 0;
	for (size_t i = 0; i < d->n; i++)
		if (d->row[i].se > 0 && isfinite(d->row[i].se))
			se[m++] = d->row[i].se;
	if (m == 0) {
		free(se);
		return PMM_OK;
	}
	qsort(se, m, sizeof *se, cmp_double);
	const double ref = se[m / 2];
	free(se);
	for (size_t i = 0; i < d->n; i++) {
		double e = d->row[i].se;
		if (!(e > 0) || !isfinite(e))
			e = ref;
		if (e < 1e-3 * ref)
			e = 1e-3 * ref;
		scale_row(d, i, ref / e);
	}
	return PMM_OK;
}

/* The second step of the joint weighting (two-stage weighted least
 * squares): the standard errors of the responses leave out the scatter that
 * enters through the regressors (the measured motion's own noise in the
 * kinematics and the removed inertia), which only the dynamic modes have. So
 * the design is fitted once with every candidate, the RMS of the residuals is
 * taken per test mode, and each mode's rows are scaled by median RMS / its
 * RMS, so that every mode counts by its actual scatter. */
static int weight_modes(pmm_design *d, const pmm_run_result *res)
{
	pmm_regress_input in = {.n = d->n, .p = d->p, .X = d->X, .y = d->y, .alpha = 0.05,
				.flags = PMM_REGRESS_NO_REFINE};
	pmm_regress_result *fit = NULL;
	pmm_error e = {0};
	int st = pmm_regress_dense(&in, &fit, &e);
	if (st != PMM_OK && st != PMM_ESINGULAR) {
		pmm_regress_result_free(fit);
		return PMM_OK;  /* nothing to learn; the selection will say why */
	}
	double ss[PMM_MODE_COUNT] = {0}, rms[PMM_MODE_COUNT] = {0}, sorted[PMM_MODE_COUNT];
	size_t cnt[PMM_MODE_COUNT] = {0}, ng = 0;
	for (size_t i = 0; fit->resid && i < d->n; i++) {
		int g = pmm_mode_index(res[d->row[i].run].mode);
		if (g < 0)
			continue;
		ss[g] += fit->resid[i] * fit->resid[i];
		cnt[g]++;
	}
	for (int g = 0; g < PMM_MODE_COUNT; g++)
		if (cnt[g] > 0 && ss[g] > 0) {
			rms[g] = sqrt(ss[g] / cnt[g]);
			sorted[ng++] = rms[g];
		}
	pmm_regress_result_free(fit);
	if (ng < 2)
		return PMM_OK;
	qsort(sorted, ng, sizeof *sorted, cmp_double);
	const double ref = sorted[ng / 2];
	for (size_t i = 0; i < d->n; i++) {
		int g = pmm_mode_index(res[d->row[i].run].mode);
		if (g < 0 || !(rms[g] > 0))
			continue;
		scale_row(d, i, ref / rms[g]);
	}
	return PMM_OK;
}

static int count_runs(const struct ctx *x, const pmm_fit_condition *fc, int dynamic)
{
	int n = 0;
	for (size_t i = 0; i < x->nres; i++)
		if (!x->res[i].flags && pmm_condition_has_run(&x->res[i], fc->h_T, fc->Fn) &&
		    pmm_mode_is_dynamic(x->res[i].mode) == dynamic)
			n++;
	return n;
}

/* The next stage of equation eq, with an empty design over terms[0..n);
 * NULL when out of memory. */
static pmm_fit_stage *new_stage(pmm_fit_condition *fc, int eq, const char *name, const pmm_term *terms,
				size_t n)
{
	pmm_fit_stage *s = &fc->stage[eq][fc->nstage[eq]++];
	s->eq = eq;
	snprintf(s->name, sizeof s->name, "%s", name);
	if (terms && !(s->design = pmm_design_new(eq, terms, n)))
		return NULL;
	return s;
}

static int fit_stages(const struct ctx *x, pmm_fit_condition *fc, int eq, pmm_fit_stage **failed)
{
	pmm_term cand[PMM_FIT_MAX_TERMS];
	size_t nc = 0;
	if (x->o->terms[eq]) {
		nc = x->o->nterms[eq] < PMM_FIT_MAX_TERMS ? x->o->nterms[eq] : PMM_FIT_MAX_TERMS;
		memcpy(cand, x->o->terms[eq], nc * sizeof *cand);
	} else {
		pmm_structure_terms(eq, 0, cand, PMM_FIT_MAX_TERMS, &nc);
		/* and what the condition's modes identify beyond eq. (5) (G, H) */
		char modes[PMM_MODE_COUNT + 1] = "";
		for (size_t i = 0, k = 0; i < x->nres; i++)
			if (pmm_condition_has_run(&x->res[i], fc->h_T, fc->Fn) && !strchr(modes, x->res[i].mode) &&
			    k < PMM_MODE_COUNT)
				modes[k++] = (char)x->res[i].mode;
		pmm_structure_add_modes(eq, modes, cand, PMM_FIT_MAX_TERMS, &nc);
	}
	if (fc->regime == PMM_REGIME_ASTERN) {
		/* the astern block: X on its terms in eta, from the steady runs */
		if (eq != PMM_EQ_X)
			return PMM_OK;
		size_t k = 0;
		for (size_t j = 0; j < nc; j++)
			if (pmm_structure_astern_term(&cand[j]))
				cand[k++] = cand[j];
		/* nothing to fit the block with: the condition is left out, and
		 * the note says why (as pmm fit for one equation does) */
		if (k == 0) {
			snprintf(fc->note, sizeof fc->note,
				 "condition %s (propeller astern) left out: no X candidate in eta "
				 "alone (add 0 n nn to the X terms to fit its astern block)", fc->label);
			return PMM_OK;
		}
		if (count_runs(x, fc, 0) == 0) {
			snprintf(fc->note, sizeof fc->note,
				 "condition %s (propeller astern) left out: no steady run to fit its "
				 "astern block on", fc->label);
			return PMM_OK;
		}
		pmm_fit_stage *s = new_stage(fc, eq, "astern", cand, k);
		if (!s)
			return PMM_ENOMEM;
		*failed = s;
		int st = add_rows(x, s->design, fc, 1, 0);
		return st == PMM_OK ? run_stage(x, s, fc, 0) : st;
	}
	int nstat = count_runs(x, fc, 0), ndyn = count_runs(x, fc, 1), turn = 0;
	for (size_t i = 0; i < x->nres; i++)  /* steady turns fit the r terms in the static stage */
		turn |= !x->res[i].flags && pmm_condition_has_run(&x->res[i], fc->h_T, fc->Fn) &&
			pmm_mode_find(x->res[i].mode) && pmm_mode_find(x->res[i].mode)->varied == PMM_VARIED_YAW_RATE;
	if (x->o->procedure == PMM_FIT_JOINT) {
		pmm_fit_stage *s = new_stage(fc, eq, "joint", cand, nc);
		if (!s)
			return PMM_ENOMEM;
		*failed = s;
		int st = add_rows(x, s->design, fc, 1, 1);
		if (st == PMM_OK)
			st = weight_rows(s->design);
		if (st == PMM_OK)
			st = weight_modes(s->design, x->res);
		return st == PMM_OK ? run_stage(x, s, fc, 1) : st;
	}
	pmm_term sterms[PMM_FIT_MAX_TERMS], dterms[PMM_FIT_MAX_TERMS];
	size_t ns = 0, nd = 0;
	for (size_t j = 0; j < nc; j++) {
		if (nstat > 0 && is_static_term(&cand[j], turn))
			sterms[ns++] = cand[j];
		else
			dterms[nd++] = cand[j];
	}
	pmm_fit_stage *ss = NULL;
	if (ns > 0) {
		if (!(ss = new_stage(fc, eq, "static", sterms, ns)))
			return PMM_ENOMEM;
		*failed = ss;
		int st = add_rows(x, ss->design, fc, 1, 0);
		if (st == PMM_OK)
			st = run_stage(x, ss, fc, 0);
		if (st != PMM_OK)
			return st;
	}
	if (nd > 0 && ndyn == 0 && ns > 0) {
		char names[200] = "", lacks[320];
		for (size_t j = 0, len = 0; j < nd && len < sizeof names - 1; j++) {
			char t[PMM_TERM_TEXT_MAX];
			pmm_term_string(&dterms[j], t, sizeof t);
			len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", j ? " " : "", t);
		}
		pmm_condition_lacks(&fc->span, eq, dterms, nd, 0, 1, lacks, sizeof lacks);
		snprintf(fc->eq_partial[eq], sizeof fc->eq_partial[eq],
			 "condition %s: equation %s fitted without its terms %s: no dynamic run identifies them "
			 "(%s)", fc->label, eq_name(eq), names, lacks);
	}
	if (nd > 0 && ndyn > 0) {
		pmm_fit_stage *ds = new_stage(fc, eq, "dynamic", NULL, 0);
		*failed = ds;
		int st = dynamic_design(x, fc, eq, dterms, nd, ss, &ds->design);
		if (st == PMM_OK)
			st = run_stage(x, ds, fc, 0);
		if (st != PMM_OK)
			return st;
	}
	return PMM_OK;
}

/* Equation eq of condition fc: its stages, or, when a stage has no more
 * rows than candidate terms, none and a note that says what it lacks. */
static int fit_equation(const struct ctx *x, pmm_fit_condition *fc, int eq)
{
	pmm_fit_stage *failed = NULL;
	int st = fit_stages(x, fc, eq, &failed);
	if (st != STAGE_UNDETERMINED)
		return st;
	char lacks[320];
	pmm_condition_lacks(&fc->span, eq, failed->design->term, failed->design->p,
			    !strcmp(failed->name, "dynamic") ? 0 : 1, !strcmp(failed->name, "dynamic") ||
			    !strcmp(failed->name, "joint"), lacks, sizeof lacks);
	snprintf(fc->eq_note[eq], sizeof fc->eq_note[eq],
		 "condition %s: equation %s left out: its %s stage has %zu observation rows for %zu candidate "
		 "terms (%s)", fc->label, eq_name(eq), failed->name, failed->design->n, failed->design->p, lacks);
	for (int s = 0; s < fc->nstage[eq]; s++)
		stage_free(&fc->stage[eq][s]);
	fc->nstage[eq] = 0;
	fc->eq_partial[eq][0] = '\0';
	return PMM_OK;
}

/* ---- the model ---- */

static int store_stage(pmm_model *m, size_t ci, const pmm_fit_stage *s)
{
	const pmm_regress_result *fit = stage_fit(s);
	for (size_t j = 0, idx = 0; j < s->design->p; j++) {
		if (!s->chosen[j])
			continue;
		const pmm_regress_coef *c = &fit->coef[idx++];
		if (c->aliased)
			continue;
		/* a parent that includes eta-children of constant eta says so */
		char note[1024];
		pmm_select_eta_note(s->sel, j, note, sizeof note);
		pmm_coef pc = {.term = s->design->term[j], .value = c->value, .se = c->se, .t = c->t,
			       .source = PMM_SOURCE_FITTED, .note = note[0] ? note : NULL};
		int st = pmm_model_set_coef(m, ci, s->eq, &pc);
		if (st != PMM_OK)
			return st;
	}
	return PMM_OK;
}

/* The smallest and largest eta, v', r', delta, drift angle and u' (the
 * PMM_RANGE_* quantities) over the unflagged runs of condition (h_T, fn),
 * dynamic runs sampled at 72 instants of a cycle of their fitted motion;
 * *surge when it has surge runs. */
static void condition_states(const pmm_run_result *res, size_t nrun, double h_T, double fn, double *lo,
			     double *hi, int *surge_out)
{
	for (int q = 0; q < PMM_RANGE_COUNT; q++) {
		lo[q] = INFINITY;
		hi[q] = -INFINITY;
	}
	int surge = 0;
	for (size_t i = 0; i < nrun; i++) {
		const pmm_run_result *r = &res[i];
		if (r->flags || !pmm_condition_has_run(r, h_T, fn))
			continue;
		int dyn = pmm_mode_is_dynamic(r->mode) && r->omega > 0.0;
		surge |= (pmm_mode_motion(r->mode) & PMM_MOTION_SURGE) != 0;
		const int J = dyn ? 72 : 1;
		for (int j = 0; j < J; j++) {
			pmm_state st;
			pmm_design_state(r, r->t0 + (dyn ? 2.0 * M_PI / r->omega * j / J : 0.0), &st);
			const double x[PMM_RANGE_COUNT] = { st.n, st.v, st.r, st.d, atan2(-st.v, 1.0 + st.u), st.u };
			for (int q = 0; q < PMM_RANGE_COUNT; q++) {
				lo[q] = fmin(lo[q], x[q]);
				hi[q] = fmax(hi[q], x[q]);
			}
		}
	}
	*surge_out = surge;
}

void pmm_condition_span_of(const pmm_run_result *res, size_t n, double h_T, double fn, pmm_condition_span *s)
{
	memset(s, 0, sizeof *s);
	double lo[PMM_RANGE_COUNT], hi[PMM_RANGE_COUNT];
	int surge;
	condition_states(res, n, h_T, fn, lo, hi, &surge);
	s->lo[PMM_SPAN_U] = INFINITY;
	s->hi[PMM_SPAN_U] = -INFINITY;
	for (size_t i = 0; i < n; i++) {
		const pmm_run_result *r = &res[i];
		if (!pmm_condition_has_run(r, h_T, fn))
			continue;
		if (r->flags) {
			s->nflagged++;
			continue;
		}
		int g = pmm_mode_index(r->mode);
		if (g >= 0)
			s->nmode[g]++;
		s->lo[PMM_SPAN_U] = fmin(s->lo[PMM_SPAN_U], r->U);
		s->hi[PMM_SPAN_U] = fmax(s->hi[PMM_SPAN_U], r->U);
	}
	static const int from[] = {[PMM_SPAN_ETA] = PMM_RANGE_ETA, [PMM_SPAN_BETA] = PMM_RANGE_BETA,
				   [PMM_SPAN_DELTA] = PMM_RANGE_DELTA, [PMM_SPAN_R] = PMM_RANGE_R};
	for (int q = PMM_SPAN_ETA; q < PMM_SPAN_COUNT; q++) {
		s->lo[q] = lo[from[q]];
		s->hi[q] = hi[from[q]];
	}
}

char *pmm_condition_lacks(const pmm_condition_span *s, int eq, const pmm_term *terms, size_t p, int steady,
			  int dynamic, char *buf, size_t size)
{
	size_t len = (size_t)snprintf(buf, size, "runs:");
	int any = 0;
	for (size_t g = 0; g < PMM_MODE_COUNT && len < size; g++)
		if (s->nmode[g]) {
			len += (size_t)snprintf(buf + len, size - len, "%s %c %zu", any ? "," : "",
						pmm_mode_at(g)->letter, s->nmode[g]);
			any = 1;
		}
	if (!any && len < size)
		len += (size_t)snprintf(buf + len, size - len, " none unflagged");
	int missing = 0;
	for (size_t g = 0; g < PMM_MODE_COUNT && len < size; g++) {
		const pmm_mode_desc *d = pmm_mode_at(g);
		if (s->nmode[g] || !(d->dynamic ? dynamic : steady))
			continue;
		pmm_term t[PMM_FIT_MAX_TERMS];
		size_t nt = 0;
		pmm_structure_terms(eq, d->letter, t, PMM_FIT_MAX_TERMS, &nt);
		int useful = 0;
		for (size_t i = 0; i < nt && !useful; i++)
			for (size_t j = 0; j < p && !useful; j++)
				useful = pmm_term_equal(&t[i], &terms[j]);
		if (useful) {
			len += (size_t)snprintf(buf + len, size - len, "%s %c (%s)", missing ? "," : "; missing modes:",
						d->letter, d->name);
			missing = 1;
		}
	}
	if (!missing && len < size)
		snprintf(buf + len, size - len, "; no mode is missing: it needs more test points than terms, "
			 "or fewer candidate terms");
	return buf;
}

/* The tested range of condition fc: the smallest and largest eta, v', r',
 * delta and drift angle over the unflagged runs that fitted it, and u'
 * when the condition has surge runs. The simulator warns outside it. */
static int record_range(pmm_model *m, size_t ci, const pmm_run_result *res, size_t nrun,
			const pmm_fit_condition *fc)
{
	double lo[PMM_RANGE_COUNT], hi[PMM_RANGE_COUNT];
	int surge;
	condition_states(res, nrun, fc->h_T, fc->Fn, lo, hi, &surge);
	for (int q = 0; q < PMM_RANGE_COUNT; q++) {
		if (q == PMM_RANGE_U && !surge)
			continue;
		if (isfinite(lo[q]) && isfinite(hi[q])) {
			int st = pmm_model_set_range(m, ci, q, lo[q], hi[q], 0);
			if (st)
				return st;
		}
	}
	return PMM_OK;
}

static int build_model(const pmm_campaign *c, const pmm_run_result *res, pmm_campaign_fit *f)
{
	f->model = pmm_model_new();
	if (!f->model)
		return PMM_ENOMEM;
	const pmm_ship *sh = &c->ship;
	const double L = sh->lpp, q = 0.5 * sh->rho;
	pmm_model_set_ship(f->model, PMM_SHIP_LPP, L, PMM_SOURCE_MEASURED, NULL, 0);
	pmm_model_set_ship(f->model, PMM_SHIP_SCALE, sh->scale, PMM_SOURCE_MEASURED, NULL, 0);
	pmm_model_set_ship(f->model, PMM_SHIP_RHO, sh->rho, PMM_SOURCE_MEASURED, NULL, 0);
	for (size_t k = 0; k < f->ncond; k++) {
		pmm_fit_condition *fc = &f->cond[k];
		if (fc->note[0]) {
			fc->model_index = (size_t)-1;
			continue;
		}
		int st = pmm_model_add_condition(f->model, fc->h_T, fc->Fn, fc->regime, &fc->model_index);
		if (st != PMM_OK)
			return st;
		size_t ci = fc->model_index;
		if (isnan(fc->n0))
			pmm_model_set_speed(f->model, ci, fc->U, PMM_SOURCE_MEASURED, "mean carriage speed of the runs", 0);
		else  /* its eta values are (n/n0)(U0/U): the simulator's eta needs the same U0 */
			pmm_model_set_speed(f->model, ci, fc->U0, PMM_SOURCE_MEASURED,
					    "the condition's reference speed U0 (eta = (n/n0)(U0/U))", 0);
		pmm_model_set_mass(f->model, ci, PMM_MASS_M, sh->mass / (q * L * L * L), PMM_SOURCE_MEASURED,
				   "campaign mass / (rho/2 Lpp^3)", 0);
		pmm_model_set_mass(f->model, ci, PMM_MASS_IZ, sh->iz / (q * L * L * L * L * L),
				   sh->iz_assumed ? PMM_SOURCE_ASSUMED : PMM_SOURCE_MEASURED,
				   sh->iz_assumed ? "radius of gyration 0.25 Lpp assumed" : "campaign Iz", 0);
		pmm_model_set_mass(f->model, ci, PMM_MASS_XG, sh->xg / L,
				   sh->xg_assumed ? PMM_SOURCE_ASSUMED : PMM_SOURCE_MEASURED,
				   sh->xg_assumed ? "xG not given: 0 assumed" : "campaign xG", 0);
		if ((st = record_range(f->model, ci, res, c->nrun, fc)) != PMM_OK)
			return st;
		for (int e = 0; e < 3; e++)
			for (int s = 0; s < fc->nstage[e]; s++)
				if ((st = store_stage(f->model, ci, &fc->stage[e][s])) != PMM_OK)
					return st;
	}
	return PMM_OK;
}

/* ---- the whole ---- */

static int analyse_all(const pmm_campaign *c, const pmm_campaign_fit_opts *o, pmm_run_result *res,
		       pmm_campaign_fit *f, pmm_error *err)
{
	const int nthreads = o->nthreads, one = o->one;
	const double h_one = o->h_T, fn_one = o->Fn;
	int *status = malloc((c->nrun ? c->nrun : 1) * sizeof *status);
	if (!status)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	pmm_run_batch b = {.nthreads = nthreads, .res = res, .status = status};
	int st = pmm_analysis_runs(c, &b, err);
	/* the runs before the first failing one (all of them when none failed)
	 * were analysed: as in a serial loop, an earlier run's inertia error
	 * comes before a later run's failure */
	size_t nok = 0;
	while (nok < c->nrun && status[nok] == PMM_OK)
		nok++;
	free(status);
	for (size_t i = 0; i < nok; i++)
		if (res[i].inertia_included)
			return pmm_error_set(err, PMM_EDATA, c->path, 0, 0,
					     "run '%s': the forces include the model's inertia; a model file needs "
					     "hydrodynamic coefficients: set remove_inertia = yes in [campaign]",
					     res[i].id);
	if (st != PMM_OK)
		return st;
	for (size_t i = 0; i < c->nrun; i++) {
		if (res[i].flags) {
			pmm_left_out *l = &f->left[f->nleft++];
			snprintf(l->id, sizeof l->id, "%s", res[i].id);
			l->flags = res[i].flags;
			continue;
		}
		if (one && !pmm_condition_has_run(&res[i], h_one, fn_one))
			continue;
		size_t k = 0;
		while (k < f->ncond && !pmm_condition_has_run(&res[i], f->cond[k].h_T, f->cond[k].Fn))
			k++;
		if (k == f->ncond) {
			pmm_condition_of_run(&res[i], &f->cond[k].h_T, &f->cond[k].Fn);
			f->ncond++;
		}
		f->cond[k].U += res[i].U;
		f->cond[k].nruns++;
	}
	for (size_t k = 0; k < f->ncond; k++) {
		pmm_fit_condition *fc = &f->cond[k];
		fc->U /= (double)fc->nruns;
		fc->regime = pmm_condition_regime(res, c->nrun, fc->h_T, fc->Fn);
		const pmm_test_condition *t = pmm_campaign_condition_find(c, fc->h_T, fc->Fn);
		snprintf(fc->name, sizeof fc->name, "%s", t ? t->name : "");
		fc->U0 = t ? t->speed : fc->U;
		fc->n0 = t ? t->propeller_rate : NAN;
		pmm_campaign_condition_label(c, fc->h_T, fc->Fn, fc->label, sizeof fc->label);
		pmm_condition_span_of(res, c->nrun, fc->h_T, fc->Fn, &fc->span);
	}
	if (one && f->ncond == 0)
		return pmm_error_set(err, PMM_EDATA, c->path, 0, 0, "no unflagged run in condition h/T %g Fn %.4f",
				     h_one, fn_one);
	return PMM_OK;
}

int pmm_campaign_fit_run(const pmm_campaign *c, const pmm_campaign_fit_opts *o,
			 pmm_campaign_fit **out, pmm_error *err)
{
	if (!c || !o || !out)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	*out = NULL;
	pmm_campaign_fit *f = calloc(1, sizeof *f);
	pmm_run_result *res = calloc(c->nrun ? c->nrun : 1, sizeof *res);
	if (f) {
		f->cond = calloc(c->nrun ? c->nrun : 1, sizeof *f->cond);
		f->left = calloc(c->nrun ? c->nrun : 1, sizeof *f->left);
	}
	if (!f || !res || !f->cond || !f->left) {
		free(res);
		pmm_campaign_fit_free(f);
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	}
	int st = analyse_all(c, o, res, f, err);
	if (st == PMM_OK && o->formed) {
		f->nrun = c->nrun;
		f->run = res;
		o->formed(o->user, f);
	}
	struct ctx x = {c, o, res, c->nrun, err, NULL};
	size_t nfitted = 0;
	for (size_t k = 0; st == PMM_OK && k < f->ncond; k++) {
		pmm_fit_condition *fc = &f->cond[k];
		for (int e = 0; st == PMM_OK && e < 3; e++)
			st = fit_equation(&x, fc, e);
		int neq = 0;
		for (int e = 0; e < 3; e++)
			neq += fc->nstage[e] > 0;
		if (st == PMM_OK && !fc->note[0] && neq == 0)
			snprintf(fc->note, sizeof fc->note, "condition %s left out: the data determine none of its "
				 "equations", fc->label);
		nfitted += st == PMM_OK && !fc->note[0];
	}
	if (st == PMM_OK && nfitted == 0) {
		/* nothing the data determine: bad input, with the first reason */
		const char *first = NULL;
		for (size_t k = 0; k < f->ncond && !first; k++)
			for (int e = 0; e < 3 && !first; e++)
				if (f->cond[k].eq_note[e][0])
					first = f->cond[k].eq_note[e];
		if (first)
			st = pmm_error_set(err, PMM_EDATA, c->path, 0, 0, "no condition of the campaign could be "
					   "fitted: %s", first);
	}
	if (st == PMM_OK)  /* repeat runs: their pure error where it is the larger (pmm/pureerror.h) */
		st = pmm_campaign_fit_pure_error(c, res, f);
	if (st == PMM_OK)
		st = build_model(c, res, f);
	f->nrun = c->nrun;
	f->run = res;
	if (st != PMM_OK) {
		if (st == PMM_ENOMEM)
			pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
		pmm_campaign_fit_free(f);
		return st;
	}
	*out = f;
	return PMM_OK;
}

/* ---- refits of the chosen model (the uncertainty's propagation) ---- */

/* The harmonic components of every term the condition's stages use, per
 * run, kept so that a refit after one run changed computes that run's
 * terms again and no other: the rows are then assembled from them, in the
 * order and with the numbers of add_rows (pmm_design_terms_harmonics is the
 * computation of pmm_design_add_harmonic, the cycle built once per run). */
#define ROWS_MAX_TERMS (3 * 2 * PMM_FIT_MAX_TERMS)

/* What a run's cached components depend on (pmm_design_state and the
 * cycle's time base): a result with the same key gives the same numbers. */
typedef struct rows_key {
	pmm_motion motion;
	double U, lpp, delta, eta, omega, t0;
} rows_key;

static void make_key(const pmm_run_result *r, rows_key *k)
{
	memset(k, 0, sizeof *k);
	k->motion = r->motion;
	k->U = r->U;
	k->lpp = r->lpp;
	k->delta = r->delta;
	k->eta = r->eta;
	k->omega = r->omega;
	k->t0 = r->fy.t0;
}

struct pmm_fit_rows {
	rows_key *key, *nominal_key;
	const pmm_campaign *c;
	const pmm_campaign_fit_opts *o;
	const pmm_campaign_fit *f;
	size_t cond;
	size_t nterm;
	pmm_term term[ROWS_MAX_TERMS];
	int Kmax;
	size_t nrun;
	unsigned char *in;     /* the run is in the condition's rows (by the fit's own results) */
	int *K;                /* per run: harmonics of its cached components */
	double **comp, **nominal;
};

size_t pmm_campaign_fit_ncoef(const pmm_campaign_fit *f, size_t cond)
{
	size_t n = 0;
	if (!f || cond >= f->ncond)
		return 0;
	const pmm_fit_condition *fc = &f->cond[cond];
	for (int e = 0; e < 3; e++)
		for (int s = 0; s < fc->nstage[e]; s++)
			for (size_t j = 0; j < fc->stage[e][s].design->p; j++)
				n += fc->stage[e][s].chosen[j] != 0;
	return n;
}

static size_t term_index(const pmm_fit_rows *rw, const pmm_term *t)
{
	for (size_t j = 0; j < rw->nterm; j++)
		if (pmm_term_equal(&rw->term[j], t))
			return j;
	return (size_t)-1;
}

static void add_term(pmm_fit_rows *rw, const pmm_term *t)
{
	if (term_index(rw, t) == (size_t)-1 && rw->nterm < ROWS_MAX_TERMS)
		rw->term[rw->nterm++] = *t;
}

void pmm_campaign_fit_rows_free(pmm_fit_rows *rw)
{
	if (!rw)
		return;
	for (size_t i = 0; rw->comp && i < rw->nrun; i++) {
		free(rw->comp[i]);
		free(rw->nominal[i]);
	}
	free(rw->comp);
	free(rw->nominal);
	free(rw->key);
	free(rw->nominal_key);
	free(rw->in);
	free(rw->K);
	free(rw);
}

int pmm_campaign_fit_rows_update(pmm_fit_rows *rw, const pmm_run_result *r, size_t run)
{
	if (!rw || !r || run >= rw->nrun)
		return PMM_EINVAL;
	if (!rw->comp[run])
		return PMM_OK;
	/* an input that moved only the forces leaves the regressors as they were */
	rows_key k;
	make_key(r, &k);
	if (!memcmp(&k, &rw->key[run], sizeof k))
		return PMM_OK;
	int st = pmm_design_terms_harmonics(r, rw->term, rw->nterm, rw->K[run], rw->comp[run]);
	rw->key[run] = k;
	if (st != PMM_OK)
		rw->key[run].U = NAN;  /* never equal: computed again next time */
	return st;
}

void pmm_campaign_fit_rows_restore(pmm_fit_rows *rw, size_t run)
{
	if (rw && run < rw->nrun && rw->comp[run] && memcmp(&rw->key[run], &rw->nominal_key[run], sizeof *rw->key)) {
		memcpy(rw->comp[run], rw->nominal[run],
		       rw->nterm * (size_t)(2 * rw->K[run] + 1) * sizeof *rw->comp[run]);
		rw->key[run] = rw->nominal_key[run];
	}
}

int pmm_campaign_fit_rows_new(const pmm_campaign *c, const pmm_campaign_fit_opts *o, const pmm_campaign_fit *f,
		     size_t cond, const pmm_run_result *res, pmm_fit_rows **out, pmm_error *err)
{
	if (!c || !o || !f || !res || !out || cond >= f->ncond || f->nrun != c->nrun)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	*out = NULL;
	pmm_fit_rows *rw = calloc(1, sizeof *rw);
	if (!rw)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	*rw = (pmm_fit_rows){.c = c, .o = o, .f = f, .cond = cond, .nrun = f->nrun};
	const pmm_fit_condition *fc = &f->cond[cond];
	for (int e = 0; e < 3; e++) {
		if (o->K[e] > rw->Kmax)
			rw->Kmax = o->K[e];
		for (int s = 0; s < fc->nstage[e]; s++) {
			const pmm_fit_stage *fs = &fc->stage[e][s];
			for (size_t j = 0; j < fs->design->p; j++)
				if (fs->chosen[j] || !strcmp(fs->name, "joint"))
					add_term(rw, &fs->design->term[j]);
		}
	}
	size_t nr = rw->nrun ? rw->nrun : 1;
	rw->in = calloc(nr, 1);
	rw->K = calloc(nr, sizeof *rw->K);
	rw->comp = calloc(nr, sizeof *rw->comp);
	rw->nominal = calloc(nr, sizeof *rw->nominal);
	rw->key = calloc(nr, sizeof *rw->key);
	rw->nominal_key = calloc(nr, sizeof *rw->nominal_key);
	int st = rw->in && rw->K && rw->comp && rw->nominal && rw->key && rw->nominal_key ? PMM_OK : PMM_ENOMEM;
	for (size_t i = 0; st == PMM_OK && i < rw->nrun; i++) {
		const pmm_run_result *m = &f->run[i];
		if (m->flags || !pmm_condition_has_run(m, fc->h_T, fc->Fn))
			continue;
		rw->in[i] = 1;
		if (!pmm_mode_is_dynamic(m->mode))
			continue;
		rw->K[i] = rw->Kmax < res[i].fx.K ? rw->Kmax : res[i].fx.K;
		size_t w = rw->nterm * (size_t)(2 * rw->K[i] + 1);
		rw->comp[i] = malloc((w + 1) * sizeof **rw->comp);
		rw->nominal[i] = malloc((w + 1) * sizeof **rw->nominal);
		if (!rw->comp[i] || !rw->nominal[i])
			st = PMM_ENOMEM;
		if (st == PMM_OK) {
			rw->key[i].U = NAN;
			st = pmm_campaign_fit_rows_update(rw, &res[i], i);
		}
		if (st == PMM_OK) {
			memcpy(rw->nominal[i], rw->comp[i], w * sizeof **rw->comp);
			rw->nominal_key[i] = rw->key[i];
		}
	}
	if (st != PMM_OK) {
		pmm_campaign_fit_rows_free(rw);
		return pmm_error_set(err, st, NULL, 0, 0, "out of memory");
	}
	*out = rw;
	return PMM_OK;
}

/* The rows of the condition's runs of the given kinds into d, as add_rows
 * makes them, the harmonic rows from the cached components. */
static int rows_add(const pmm_fit_rows *rw, const pmm_run_result *res, pmm_design *d, int steady,
		    int dynamic)
{
	size_t idx[2 * PMM_FIT_MAX_TERMS];
	for (size_t j = 0; j < d->p; j++)
		if ((idx[j] = term_index(rw, &d->term[j])) == (size_t)-1)
			return PMM_EINVAL;
	double x[2 * PMM_FIT_MAX_TERMS];
	for (size_t i = 0; i < rw->nrun; i++) {
		if (!rw->in[i])
			continue;
		const pmm_run_result *r = &res[i];
		int st = PMM_OK;
		if (!pmm_mode_is_dynamic(r->mode)) {
			if (steady)
				st = pmm_design_add_steady(d, r, (int)i);
		} else if (dynamic) {
			int K = rw->o->K[d->eq];
			if (K > r->fx.K)
				K = r->fx.K;
			const pmm_fourier *f = d->eq == PMM_EQ_X ? &r->fx : d->eq == PMM_EQ_Y ? &r->fy : &r->fn_;
			const size_t w = (size_t)(2 * rw->K[i] + 1);
			for (int slot = 0; st == PMM_OK && slot <= 2 * K; slot++) {
				for (size_t j = 0; j < d->p; j++)
					x[j] = rw->comp[i][idx[j] * w + (size_t)slot];
				int k = (slot + 1) / 2;
				pmm_row_info ri = {(int)i, slot == 0 ? 'm' : slot % 2 ? 'c' : 's', k, 0,
						   slot == 0 ? f->se_c0 : slot % 2 ? f->se_a[k] : f->se_b[k]};
				double y = slot == 0 ? f->c0 : slot % 2 ? f->a[k] : f->b[k];
				st = pmm_design_add_row(d, x, y, ri);
			}
		}
		if (st != PMM_OK)
			return st;
	}
	return PMM_OK;
}

/* Least squares of d on the columns chosen[] (all when NULL): coef in
 * column order, NaN for an aliased one; b0 (may be NULL) the same with 0. */
static int solve_chosen(const pmm_design *d, const unsigned char *chosen, double *coef, double *b0,
			pmm_error *err)
{
	size_t k = 0;
	for (size_t j = 0; j < d->p; j++)
		k += !chosen || chosen[j];
	if (k == 0)
		return PMM_OK;
	double *X = malloc(d->n * k * sizeof *X);
	if (!X)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	for (size_t j = 0, q = 0; j < d->p; j++) {
		if (chosen && !chosen[j])
			continue;
		for (size_t i = 0; i < d->n; i++)
			X[i * k + q] = d->X[i * d->p + j];
		q++;
	}
	pmm_regress_input in = {.n = d->n, .p = k, .X = X, .y = d->y, .flags = PMM_REGRESS_NO_ROW_VECTORS};
	pmm_regress_result *fit = NULL;
	int st = pmm_regress_dense(&in, &fit, err);
	if (st == PMM_OK || st == PMM_ESINGULAR) {
		for (size_t q = 0; q < k; q++) {
			coef[q] = fit->coef[q].aliased ? NAN : fit->coef[q].value;
			if (b0)
				b0[q] = fit->coef[q].value;
		}
		st = PMM_OK;
	}
	pmm_regress_result_free(fit);
	free(X);
	return st;
}

int pmm_campaign_fit_rows_solve(const pmm_fit_rows *rw, const pmm_run_result *res, double *coef, pmm_error *err)
{
	if (!rw || !res || !coef)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	const pmm_fit_condition *fc = &rw->f->cond[rw->cond];
	size_t q = 0;
	int st = PMM_OK;
	for (int e = 0; st == PMM_OK && e < 3; e++) {
		pmm_term held[PMM_FIT_MAX_TERMS];
		double hb[PMM_FIT_MAX_TERMS];
		size_t nh = 0;
		for (int s = 0; st == PMM_OK && s < fc->nstage[e]; s++) {
			const pmm_fit_stage *fs = &fc->stage[e][s];
			const pmm_design *D = fs->design;
			pmm_term terms[2 * PMM_FIT_MAX_TERMS];
			size_t k = 0;
			for (size_t j = 0; j < D->p; j++)
				if (fs->chosen[j])
					terms[k++] = D->term[j];
			pmm_design *d = NULL;
			const unsigned char *cols = NULL;
			if (!strcmp(fs->name, "joint")) {
				/* the weights come from a fit on every candidate */
				d = pmm_design_new(e, D->term, D->p);
				st = d ? rows_add(rw, res, d, 1, 1) : PMM_ENOMEM;
				if (st == PMM_OK)
					st = weight_rows(d);
				if (st == PMM_OK)
					st = weight_modes(d, res);
				cols = fs->chosen;
			} else if (!strcmp(fs->name, "dynamic")) {
				if (k) {
					pmm_term all[3 * PMM_FIT_MAX_TERMS];
					memcpy(all, held, nh * sizeof *held);
					memcpy(all + nh, terms, k * sizeof *terms);
					pmm_design *full = pmm_design_new(e, all, nh + k);
					st = full ? rows_add(rw, res, full, 0, 1) : PMM_ENOMEM;
					if (st == PMM_OK)
						st = subtract_held(full, nh, hb, &d);
					pmm_design_free(full);
				}
			} else if (k) {
				d = pmm_design_new(e, terms, k);
				st = d ? rows_add(rw, res, d, 1, 0) : PMM_ENOMEM;
			}
			double b0[PMM_FIT_MAX_TERMS];
			if (st == PMM_OK && d)
				st = solve_chosen(d, cols, coef + q, b0, err);
			if (st == PMM_OK && strcmp(fs->name, "dynamic")) {
				memcpy(held, terms, k * sizeof *terms);
				memcpy(hb, b0, k * sizeof *hb);
				nh = k;
			}
			pmm_design_free(d);
			q += k;
		}
	}
	if (st == PMM_ENOMEM)
		pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	return st;
}

int pmm_campaign_fit_refit(const pmm_campaign *c, const pmm_campaign_fit_opts *o,
			   const pmm_campaign_fit *f, size_t cond, const pmm_run_result *res,
			   double *coef, pmm_error *err)
{
	pmm_fit_rows *rw = NULL;
	int st = pmm_campaign_fit_rows_new(c, o, f, cond, res, &rw, err);
	if (st == PMM_OK)
		st = pmm_campaign_fit_rows_solve(rw, res, coef, err);
	pmm_campaign_fit_rows_free(rw);
	return st;
}
