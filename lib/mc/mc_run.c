/* Monte Carlo over manoeuvres: per thread a private copy of the fitted
 * condition and one simulator result (made once), per draw the drawn
 * coefficients written into the copy, the ship compiled and every
 * manoeuvre sailed; then the summaries per manoeuvre and measure over the
 * draws that completed it, and the counts of those that did not. */
#include "mc_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void pmm_mc_default(pmm_mc_opts *o)
{
	memset(o, 0, sizeof *o);
	o->ndraws = PMM_MC_DEFAULT_DRAWS;
	o->seed = 1;
	o->nthreads = 1;
	pmm_sim_config_default(&o->cfg);
	o->nman = 2;
	pmm_sim_manoeuvre_default(&o->man[0], PMM_SIM_TURN);
	pmm_sim_manoeuvre_default(&o->man[1], PMM_SIM_ZIGZAG);
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* R's type 7: x[(n-1) p] by linear interpolation of the sorted values. */
static double quantile(const double *s, size_t n, double p)
{
	double h = (double)(n - 1) * p;
	size_t lo = (size_t)floor(h);
	if (lo + 1 >= n)
		return s[n - 1];
	return s[lo] + (h - (double)lo) * (s[lo + 1] - s[lo]);
}

void pmm_mc_summarise(const double *x, size_t n, size_t stride, double *work,
		      pmm_mc_stat *st)
{
	size_t m = 0;
	for (size_t i = 0; i < n; i++)
		if (isfinite(x[i * stride]))
			work[m++] = x[i * stride];
	st->n = m;
	st->mean = st->sd = st->q025 = st->q975 = st->min = st->max = NAN;
	if (m == 0)
		return;
	/* two passes: the mean, then the squares about it */
	double sum = 0;
	for (size_t i = 0; i < m; i++)
		sum += work[i];
	double mean = sum / (double)m, ss = 0;
	for (size_t i = 0; i < m; i++)
		ss += (work[i] - mean) * (work[i] - mean);
	st->mean = mean;
	st->sd = m > 1 ? sqrt(ss / (double)(m - 1)) : NAN;
	qsort(work, m, sizeof *work, cmp_double);
	st->min = work[0];
	st->max = work[m - 1];
	st->q025 = quantile(work, m, 0.025);
	st->q975 = quantile(work, m, 0.975);
}

/* ---- the manoeuvre evaluator ---- */

typedef struct man_ctx {
	const pmm_mc_source *src;
	const pmm_mc_opts *o;
	size_t nmeasure[PMM_MC_MAX_MANOEUVRES];
	const char *name[PMM_MC_MAX_MANOEUVRES][PMM_SIM_MAX_MEASURES];
	size_t offset[PMM_MC_MAX_MANOEUVRES]; /* of the status slot; then the
					       * tested-range slot (1: the run left
					       * it), then the measures */
	size_t nout;
} man_ctx;

typedef struct man_ws {
	pmm_model *model;
	pmm_sim_result res;
} man_ws;

static int man_ws_new(void *user, void **out)
{
	const man_ctx *c = user;
	man_ws *w = calloc(1, sizeof *w);
	if (!w)
		return PMM_ENOMEM;
	pmm_sim_result_init(&w->res);
	int st = pmm_model_copy_condition(c->src->model, 0, &w->model);
	if (st) {
		free(w);
		return st;
	}
	*out = w;
	return PMM_OK;
}

static void man_ws_free(void *p)
{
	man_ws *w = p;
	if (!w)
		return;
	pmm_sim_result_free(&w->res);
	pmm_model_free(w->model);
	free(w);
}

/* Sails every manoeuvre with ship; out holds per manoeuvre the status,
 * whether it left the tested range, and then its measures. */
static int sail(const man_ctx *c, const pmm_sim_ship *ship, pmm_sim_result *res, double *out)
{
	for (size_t m = 0; m < c->o->nman; m++) {
		double *o = out + c->offset[m];
		int st = pmm_sim_run(ship, &c->o->cfg, &c->o->man[m], res);
		if (st == PMM_ENOMEM)
			return st;
		o[0] = st;
		o[1] = res->nrange_warn > 0;
		for (size_t k = 0; k < c->nmeasure[m]; k++)
			o[2 + k] = st ? NAN : pmm_sim_result_get(res, c->name[m][k]);
	}
	return PMM_OK;
}

static int man_eval(void *user, void *p, const double *coef, double *out)
{
	const man_ctx *c = user;
	man_ws *w = p;
	for (size_t k = 0; k < c->nout; k++)
		out[k] = NAN;
	int st = mc_model_set(w->model, 0, c->src, coef);
	pmm_sim_ship *ship = NULL;
	if (!st)
		st = pmm_sim_ship_new(w->model, 0, &ship, NULL);
	if (st)
		return st == PMM_ENOMEM ? st : PMM_EDATA;
	st = sail(c, ship, &w->res, out);
	pmm_sim_ship_free(ship);
	return st;
}

/* ---- the run ---- */

static int check_opts(const pmm_mc_opts *o)
{
	if (o->ndraws == 0 || o->nman == 0 || o->nman > PMM_MC_MAX_MANOEUVRES)
		return PMM_ERANGE;
	if (o->nthreads < 0 || o->nthreads > PMM_MC_MAX_THREADS)
		return PMM_ERANGE;
	return PMM_OK;
}

/* The nominal runs: their measures name the columns. */
static int nominal(man_ctx *c, pmm_mc_result *r, pmm_error *err)
{
	pmm_sim_ship *ship = NULL;
	int st = pmm_sim_ship_new(c->src->model, 0, &ship, err);
	if (st)
		return st;
	pmm_sim_result res;
	pmm_sim_result_init(&res);
	size_t off = 0;
	for (size_t m = 0; m < c->o->nman; m++) {
		pmm_mc_manoeuvre *M = &r->man[m];
		M->man = c->o->man[m];
		int s = pmm_sim_run(ship, &c->o->cfg, &c->o->man[m], &res);
		if (s == PMM_ERANGE || s == PMM_EINVAL || s == PMM_ENOMEM) {
			st = pmm_error_set(err, s, NULL, 0, 0, "%s: %s", pmm_sim_kind_name(M->man.kind),
					   res.message[0] ? res.message : pmm_error_string(s));
			break;
		}
		M->nominal_status = s;
		snprintf(M->nominal_message, sizeof M->nominal_message, "%s", res.message);
		M->range_checked = res.range_checked;
		M->nominal_nrange = res.nrange_warn;
		memcpy(M->nominal_range, res.range_warn, sizeof M->nominal_range);
		r->L = res.L;
		M->nmeasure = res.nmeasure;
		c->nmeasure[m] = res.nmeasure;
		for (size_t k = 0; k < res.nmeasure; k++) {
			M->stat[k].name = res.measure[k].name;
			M->stat[k].unit = res.measure[k].unit;
			M->stat[k].length = res.measure[k].length;
			M->stat[k].nominal = res.measure[k].value;
			c->name[m][k] = res.measure[k].name;
		}
		c->offset[m] = off;
		off += 2 + res.nmeasure;
	}
	c->nout = off;
	pmm_sim_result_free(&res);
	pmm_sim_ship_free(ship);
	return st;
}

/* The message of draw i's manoeuvre m, sailed again (runs are
 * deterministic, so this is the message the draw had); with range set, its
 * first tested-range warning instead. */
static void problem_text(const man_ctx *c, size_t i, size_t m, int range, char *buf, size_t size)
{
	double *coef = malloc((c->src->ncoef + 1) * sizeof *coef);
	pmm_model *model = NULL;
	pmm_sim_ship *ship = NULL;
	pmm_sim_result res;
	pmm_sim_result_init(&res);
	snprintf(buf, size, "draw %zu", i);
	if (coef && !pmm_mc_source_draw(c->src, c->o->seed, i, coef) &&
	    !pmm_model_copy_condition(c->src->model, 0, &model) &&
	    !mc_model_set(model, 0, c->src, coef) && !pmm_sim_ship_new(model, 0, &ship, NULL)) {
		int st = pmm_sim_run(ship, &c->o->cfg, &c->o->man[m], &res);
		char w[320];
		if (range && res.nrange_warn)
			snprintf(buf, size, "draw %zu: %s", i, pmm_sim_range_describe(&res.range_warn[0], w, sizeof w));
		else
			snprintf(buf, size, "draw %zu: %s", i, res.message[0] ? res.message : pmm_error_string(st));
	}
	pmm_sim_result_free(&res);
	pmm_sim_ship_free(ship);
	pmm_model_free(model);
	free(coef);
}

static void count_outcomes(const man_ctx *c, pmm_mc_result *r, const double *values,
			   const int *status)
{
	for (size_t i = 0; i < r->ndraws; i++) {
		if (status[i] == PMM_ESINGULAR)
			r->n_nodraw++;
		else if (status[i])
			r->n_invalid++;
		if (status[i])
			continue;
		for (size_t m = 0; m < r->nman; m++) {
			int s = (int)values[i * c->nout + c->offset[m]];
			pmm_mc_manoeuvre *M = &r->man[m];
			if (s == PMM_OK) {
				M->n_ok++;
				if (values[i * c->nout + c->offset[m] + 1] != 0.0 && !M->n_outside++)
					problem_text(c, i, m, 1, M->first_outside, sizeof M->first_outside);
				continue;
			}
			if (s == PMM_EDIVERGE)
				M->n_diverged++;
			else
				M->n_failed++;
			if (!M->first_problem[0])
				problem_text(c, i, m, 0, M->first_problem, sizeof M->first_problem);
		}
	}
}

static int summarise_all(const man_ctx *c, pmm_mc_result *r, double *values, const int *status)
{
	double *work = malloc(r->ndraws * sizeof *work);
	if (!work)
		return PMM_ENOMEM;
	/* a draw counts for a manoeuvre only when it completed it */
	for (size_t i = 0; i < r->ndraws; i++)
		for (size_t m = 0; m < r->nman; m++) {
			double *o = values + i * c->nout + c->offset[m];
			if (status[i] || o[0] != PMM_OK)
				for (size_t k = 0; k < c->nmeasure[m]; k++)
					o[2 + k] = NAN;
		}
	int st = PMM_OK;
	for (size_t m = 0; !st && m < r->nman; m++) {
		pmm_mc_manoeuvre *M = &r->man[m];
		for (size_t k = 0; k < M->nmeasure; k++)
			pmm_mc_summarise(values + c->offset[m] + 2 + k, r->ndraws, c->nout, work, &M->stat[k]);
		if (!c->o->keep_values || M->nmeasure == 0)
			continue;
		M->values = malloc(r->ndraws * M->nmeasure * sizeof *M->values);
		if (!M->values) {
			st = PMM_ENOMEM;
			break;
		}
		for (size_t i = 0; i < r->ndraws; i++)
			memcpy(M->values + i * M->nmeasure, values + i * c->nout + c->offset[m] + 2,
			       M->nmeasure * sizeof *M->values);
	}
	free(work);
	return st;
}

void pmm_mc_result_free(pmm_mc_result *r)
{
	if (!r)
		return;
	for (size_t m = 0; m < r->nman; m++)
		free(r->man[m].values);
	free(r);
}

int pmm_mc_run(const pmm_mc_source *src, const pmm_mc_opts *o, pmm_mc_result **out,
	       pmm_error *err)
{
	pmm_error_clear(err);
	if (!src || !o || !out)
		return PMM_EINVAL;
	*out = NULL;
	int st = check_opts(o);
	if (st)
		return pmm_error_set(err, st, NULL, 0, 0, "draws, manoeuvres or threads out of range");
	pmm_error_gsl_quiet();
	man_ctx *c = calloc(1, sizeof *c);
	pmm_mc_result *r = calloc(1, sizeof *r);
	if (!c || !r) {
		free(c);
		free(r);
		return PMM_ENOMEM;
	}
	c->src = src;
	c->o = o;
	r->ndraws = o->ndraws;
	r->method = src->method;
	r->nman = o->nman;
	st = nominal(c, r, err);
	double *values = NULL;
	int *status = NULL;
	if (!st) {
		values = malloc(o->ndraws * c->nout * sizeof *values);
		status = calloc(o->ndraws, sizeof *status);
		st = values && status ? PMM_OK : PMM_ENOMEM;
	}
	if (!st) {
		mc_engine e = {.user = c, .nout = c->nout, .ws_new = man_ws_new, .ws_free = man_ws_free,
			       .eval = man_eval};
		st = mc_engine_run(src, o, &e, values, status);
		if (st == PMM_EFAILED)
			pmm_error_set(err, st, NULL, 0, 0, "the Monte Carlo run was stopped or a thread failed");
	}
	if (!st) {
		count_outcomes(c, r, values, status);
		st = summarise_all(c, r, values, status);
	}
	free(values);
	free(status);
	free(c);
	if (st) {
		pmm_mc_result_free(r);
		return st;
	}
	*out = r;
	return PMM_OK;
}
