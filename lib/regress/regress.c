/* The engine-independent half of the least-squares module: input checks,
 * the result object, and the statistics that turn coefficients, (X'X)^-1
 * and residuals into a significance report. Both engines end here, so a
 * dense and a sparse fit of the same data report by the same formulas
 * (docs/statistics.md; R's summary.lm conventions for centred versus
 * uncentred R^2 and F). */
#include "regress_private.h"

#include <gsl/gsl_cdf.h>

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

double pmm_regress_default_tol_(size_t n, size_t p)
{
	return 20.0 * (double)(n + p) * DBL_EPSILON;
}

int pmm_regress_wants_refine_(unsigned flags, double cond, double fit2, double res2)
{
	if (flags & PMM_REGRESS_NO_REFINE)
		return 0;
	if ((flags & PMM_REGRESS_ALWAYS_REFINE) || !(fit2 > 0.0) || !isfinite(cond) ||
	    !(res2 >= 0.0))
		return 1;
	/* an exact fit: the refined path's extended-precision residuals make
	 * its RSS exactly 0 */
	if (res2 <= 1e4 * DBL_EPSILON * DBL_EPSILON * fit2)
		return 1;
	double eta = DBL_EPSILON * (cond + cond * cond * sqrt(res2 / fit2));
	return !(eta <= PMM_REGRESS_REFINE_ETA_);
}

double pmm_regress_uss_(const double *v, size_t n, size_t stride)
{
	double s = 0.0;
	for (size_t i = 0; i < n; i++)
		s += v[i * stride] * v[i * stride];
	return s;
}

double pmm_regress_css_(const double *v, size_t n, size_t stride)
{
	if (n == 0)
		return 0.0;
	double mean = 0.0;
	for (size_t i = 0; i < n; i++)
		mean += v[i * stride];
	mean /= (double)n;
	double s = 0.0;
	for (size_t i = 0; i < n; i++) {
		double d = v[i * stride] - mean;
		s += d * d;
	}
	return s;
}

/* A threshold field: 0 means the default, otherwise it must be positive
 * and finite. */
static int resolve_positive(double given, double dflt, double *out)
{
	if (given == 0.0) {
		*out = dflt;
		return 1;
	}
	*out = given;
	return given > 0.0 && isfinite(given);
}

/* What does not depend on the engine (pmm_regress_begin_). */
static int check_common(const pmm_regress_input *in,
			pmm_regress_opts_ *o, pmm_error *err)
{
	if (!in || !o)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: NULL input");
	if (!in->y)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: NULL response y");
	if (in->p == 0)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: the design has no columns");
	if (in->has_intercept && in->intercept_col >= in->p)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: intercept column %zu out of range (p = %zu)",
				     in->intercept_col, in->p);
	if (in->alpha != 0.0 && !(in->alpha > 0.0 && in->alpha < 1.0))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: alpha %g not in (0, 1)", in->alpha);
	o->alpha = in->alpha != 0.0 ? in->alpha : PMM_REGRESS_ALPHA_DEFAULT;
	if (!resolve_positive(in->rank_tol,
			      pmm_regress_default_tol_(in->n, in->p), &o->rank_tol) ||
	    o->rank_tol >= 1.0)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: rank tolerance %g not in (0, 1)",
				     in->rank_tol);
	if (!resolve_positive(in->cond_warn, PMM_REGRESS_COND_WARN_DEFAULT,
			      &o->cond_warn) ||
	    !resolve_positive(in->vif_warn, PMM_REGRESS_VIF_WARN_DEFAULT,
			      &o->vif_warn))
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: warning thresholds must be positive");
	o->flags = in->flags;
	o->rows = !(in->flags & PMM_REGRESS_NO_ROW_VECTORS);

	int saturated_ok = (in->flags & PMM_REGRESS_ALLOW_SATURATED) != 0;
	if (in->n < in->p || (in->n == in->p && !saturated_ok))
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "regress: %zu observations for %zu coefficients: "
				     "least squares needs n > p (no residual degrees of freedom)",
				     in->n, in->p);
	for (size_t i = 0; i < in->n; i++)
		if (!isfinite(in->y[i]))
			return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
					     "regress: response y[%zu] is not finite", i);
	return PMM_OK;
}

int pmm_regress_begin_(const pmm_regress_input *in, pmm_regress_result **out,
		       pmm_regress_opts_ *o, pmm_regress_design_check_ check, pmm_error *err)
{
	if (!out)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "regress: NULL result pointer");
	*out = NULL;
	int status = check_common(in, o, err);
	if (status == PMM_OK && check)
		status = check(in, err);
	if (status == PMM_OK)
		pmm_error_gsl_quiet();
	return status;
}

int pmm_regress_nomem_(pmm_regress_result *res, const pmm_regress_input *in, const char *what,
		       pmm_error *err)
{
	pmm_regress_result_free(res);
	return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0,
			     "regress: out of memory for a %zu x %zu %s", in->n, in->p, what);
}

int pmm_regress_done_(pmm_regress_result *res, int status, const char *engine,
		      pmm_regress_result **out, pmm_error *err)
{
	if (status != PMM_OK && status != PMM_ESINGULAR) {
		pmm_regress_result_free(res);
		return pmm_error_set(err, status, NULL, 0, 0, "regress: %s in %s",
				     pmm_error_string(status), engine);
	}
	if (status == PMM_ESINGULAR)
		pmm_error_set(err, status, NULL, 0, 0,
			      "regress: rank %zu < %zu columns (%zu aliased)",
			      res->rank, res->ncol, res->n_aliased);
	*out = res;
	return status;
}

/* Copies the column names (or makes "x1".."xp") into one block owned by
 * the result, so that the result outlives the caller's strings. */
static int copy_names(pmm_regress_result *res, const char *const *names,
		      size_t p)
{
	size_t total = 0;
	for (size_t j = 0; j < p; j++)
		total += (names && names[j] ? strlen(names[j]) : 24) + 1;
	res->names_storage_ = malloc(total);
	if (!res->names_storage_)
		return PMM_ENOMEM;
	char *at = res->names_storage_;
	for (size_t j = 0; j < p; j++) {
		size_t room = (names && names[j] ? strlen(names[j]) : 24) + 1;
		if (names && names[j])
			memcpy(at, names[j], room);
		else
			snprintf(at, room, "x%zu", j + 1);
		res->coef[j].name = at;
		at += room;
	}
	return PMM_OK;
}

pmm_regress_result *pmm_regress_result_alloc_(const pmm_regress_input *in,
					      const pmm_regress_opts_ *o,
					      pmm_regress_method method)
{
	pmm_regress_result *res = calloc(1, sizeof *res);
	if (!res)
		return NULL;
	size_t n = in->n, p = in->p;
	res->method = method;
	res->n = n;
	res->ncol = p;
	res->has_intercept = in->has_intercept != 0;
	res->intercept_col = in->has_intercept ? in->intercept_col : 0;
	res->convention = in->has_intercept ? PMM_REGRESS_CENTRED
					    : PMM_REGRESS_UNCENTRED;
	res->alpha = o->alpha;
	res->rank_tol = o->rank_tol;
	res->cond_warn = o->cond_warn;
	res->vif_warn = o->vif_warn;
	res->coef = calloc(p, sizeof *res->coef);
	res->cov_unscaled = calloc(p * p, sizeof *res->cov_unscaled);
	if (o->rows) {
		res->fitted = calloc(n, sizeof *res->fitted);
		res->resid = calloc(n, sizeof *res->resid);
		res->leverage = calloc(n, sizeof *res->leverage);
	}
	if (!res->coef || !res->cov_unscaled ||
	    (o->rows && (!res->fitted || !res->resid || !res->leverage)) ||
	    copy_names(res, in->names, p) != PMM_OK) {
		pmm_regress_result_free(res);
		return NULL;
	}
	return res;
}

int pmm_regress_alloc_aliased_(pmm_regress_result *res, size_t n_aliased)
{
	res->n_aliased = n_aliased;
	if (n_aliased == 0)
		return PMM_OK;
	res->aliased = calloc(n_aliased, sizeof *res->aliased);
	res->alias_comb = calloc(n_aliased * res->ncol, sizeof *res->alias_comb);
	return res->aliased && res->alias_comb ? PMM_OK : PMM_ENOMEM;
}

void pmm_regress_result_free(pmm_regress_result *res)
{
	if (!res)
		return;
	free(res->coef);
	free(res->cov_unscaled);
	free(res->fitted);
	free(res->resid);
	free(res->leverage);
	free(res->aliased);
	free(res->alias_comb);
	free(res->names_storage_);
	free(res);
}

/* Two-sided p-value of a t statistic; an infinite t (an exact fit) is
 * certainly significant, which GSL need not know. */
static double t_pvalue(double t, double df)
{
	if (isnan(t))
		return NAN;
	if (isinf(t))
		return 0.0;
	return 2.0 * gsl_cdf_tdist_Q(fabs(t), df);
}

/* SE, t, p and CI of every estimable coefficient. */
static void coef_stats(pmm_regress_result *res)
{
	size_t p = res->ncol;
	double df = (double)res->df_resid;
	for (size_t j = 0; j < p; j++) {
		pmm_regress_coef *c = &res->coef[j];
		if (c->aliased || res->saturated) {
			c->se = c->t = c->p_value = c->ci_low = c->ci_high = NAN;
			if (c->aliased)
				c->value = 0.0;
			continue;
		}
		double v = res->cov_unscaled[j * p + j];
		c->se = res->s * sqrt(v > 0.0 ? v : 0.0);
		if (c->se > 0.0)
			c->t = c->value / c->se;
		else
			c->t = c->value == 0.0 ? 0.0 : copysign(INFINITY, c->value);
		c->p_value = t_pvalue(c->t, df);
		c->ci_low = c->value - res->t_crit * c->se;
		c->ci_high = c->value + res->t_crit * c->se;
	}
}

/* VIF_j = [(X'X)^-1]_jj * S_jj: with an intercept S_jj is centred and this
 * is 1/(1 - R_j^2) of x_j on the other columns; without one it is the
 * uncentred analogue (flagged, as car::vif warns). */
static void vif_stats(pmm_regress_result *res, const double *colss)
{
	size_t p = res->ncol;
	if (!res->has_intercept)
		res->warnings |= PMM_REGRESS_WARN_UNCENTRED_VIF;
	for (size_t j = 0; j < p; j++) {
		pmm_regress_coef *c = &res->coef[j];
		if (c->aliased || (res->has_intercept && j == res->intercept_col)) {
			c->vif = NAN;
			continue;
		}
		c->vif = res->cov_unscaled[j * p + j] * colss[j];
		if (c->vif > res->vif_warn)
			res->warnings |= PMM_REGRESS_WARN_VIF;
	}
}

/* R^2, adjusted R^2, F and its critical value, per the convention. */
static void model_stats(pmm_regress_result *res)
{
	double n = (double)res->n, df = (double)res->df_resid;
	double dfm = (double)res->df_model;
	res->mss = res->tss - res->rss;
	res->r2 = res->tss > 0.0 ? 1.0 - res->rss / res->tss : NAN;
	res->r = res->r2 >= 0.0 ? sqrt(res->r2) : NAN;
	double n_int = res->has_intercept ? 1.0 : 0.0;
	res->f_df1 = dfm;
	res->f_df2 = df;
	if (res->saturated) {
		res->adj_r2 = res->f = res->f_p = res->f_crit = NAN;
		return;
	}
	res->adj_r2 = 1.0 - (1.0 - res->r2) * (n - n_int) / df;
	if (res->df_model == 0) {
		res->f = res->f_p = res->f_crit = NAN;
		return;
	}
	double s2 = res->s * res->s;
	if (s2 > 0.0)
		res->f = (res->mss / dfm) / s2;
	else
		res->f = res->mss > 0.0 ? INFINITY : NAN;
	if (isnan(res->f))
		res->f_p = NAN;
	else if (isinf(res->f))
		res->f_p = 0.0;
	else
		res->f_p = gsl_cdf_fdist_Q(res->f, dfm, df);
	res->f_crit = gsl_cdf_fdist_Qinv(res->alpha, dfm, df);
}

/* AIC and BIC as R's extractAIC (no constant), and PRESS from leverages. */
static void criteria(pmm_regress_result *res)
{
	double n = (double)res->n, k = (double)res->rank;
	double l = res->rss > 0.0 ? n * log(res->rss / n) : -INFINITY;
	res->aic = l + 2.0 * k;
	res->bic = l + k * log(n);
	if (!res->resid || !res->leverage) {
		res->press = NAN;
		return;
	}
	double press = 0.0;
	for (size_t i = 0; i < res->n; i++) {
		double m = 1.0 - res->leverage[i];
		if (m <= 1e-12) {
			/* the row alone determines a coefficient: leaving it
			 * out makes the refit rank deficient */
			res->warnings |= PMM_REGRESS_WARN_LEVERAGE;
			press = INFINITY;
			break;
		}
		double e = res->resid[i] / m;
		press += e * e;
	}
	res->press = press;
}

int pmm_regress_finish_(pmm_regress_result *res, const double *y,
			const double *colss)
{
	res->df_resid = res->n - res->rank;
	res->df_model = res->has_intercept && res->rank > 0 ? res->rank - 1
							     : res->rank;
	res->saturated = res->df_resid == 0;
	res->tss = res->convention == PMM_REGRESS_CENTRED
			   ? pmm_regress_css_(y, res->n, 1)
			   : pmm_regress_uss_(y, res->n, 1);
	if (res->saturated) {
		res->warnings |= PMM_REGRESS_WARN_SATURATED;
		/* GSL's inverse cdfs return NaN for df < 1: say so instead */
		res->s = res->t_crit = NAN;
	} else {
		res->s = sqrt(res->rss / (double)res->df_resid);
		res->t_crit = gsl_cdf_tdist_Qinv(res->alpha / 2.0,
						 (double)res->df_resid);
	}
	coef_stats(res);
	vif_stats(res, colss);
	model_stats(res);
	criteria(res);
	if (!(res->cond <= res->cond_warn))
		res->warnings |= PMM_REGRESS_WARN_COND;
	if (res->rank < res->ncol) {
		res->warnings |= PMM_REGRESS_WARN_ALIASED;
		res->status = PMM_ESINGULAR;
	} else {
		res->status = PMM_OK;
	}
	return res->status;
}

/* Appends with snprintf semantics: *len counts what the full text needs. */
static void append(char *buf, size_t size, size_t *len, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));

static void append(char *buf, size_t size, size_t *len, const char *fmt, ...)
{
	size_t room = buf && *len < size ? size - *len : 0;
	va_list ap;
	va_start(ap, fmt);
	int k = vsnprintf(room ? buf + *len : NULL, room, fmt, ap);
	va_end(ap);
	if (k > 0)
		*len += (size_t)k;
}

size_t pmm_regress_aliased_text(const pmm_regress_result *res, char *buf,
				size_t size)
{
	size_t len = 0;
	if (buf && size)
		buf[0] = '\0';
	if (!res)
		return 0;
	size_t p = res->ncol;
	for (size_t a = 0; a < res->n_aliased; a++) {
		const double *c = res->alias_comb + a * p;
		double big = 0.0;
		for (size_t j = 0; j < p; j++)
			big = fmax(big, fabs(c[j]));
		append(buf, size, &len, "%s =", res->coef[res->aliased[a]].name);
		int terms = 0;
		for (size_t j = 0; j < p; j++) {
			if (c[j] == 0.0 || fabs(c[j]) < 1e-9 * big)
				continue;
			if (terms == 0)
				append(buf, size, &len, " %.6g*%s", c[j],
				       res->coef[j].name);
			else
				append(buf, size, &len, " %c %.6g*%s",
				       c[j] < 0 ? '-' : '+', fabs(c[j]),
				       res->coef[j].name);
			terms++;
		}
		append(buf, size, &len, "%s\n", terms ? "" : " 0 (a zero column)");
	}
	return len;
}
