/* Tests of the Monte Carlo (pmm/mc.h) on the shipped simulated Esso Osaka
 * campaign, against things computed independently of the draw code:
 * - a linear-in-parameters measure a'b: its Monte Carlo SD against the
 *   exact value sqrt(a' S a), S built here from the fit's own s^2 (X'X)^-1
 *   with the static stage's covariance carried into the dynamic stage
 *   through a gain computed here, within the sampling error of an SD, and
 *   the mean against a'b; and pmm_mc_source_covariance_matrix against S;
 * - the tactical diameter of the 35 deg turn: the Monte Carlo SD against the
 *   delta method (gradient by central differences of the simulator on
 *   models perturbed here, one coefficient at a time);
 * - determinism: the same seed gives the same numbers, bit for bit, on one
 *   thread and on two; another seed gives other numbers;
 * - the bootstrap: unit multiplicities reproduce the fit; same seed, same
 *   numbers on 1 and 2 threads;
 * - bookkeeping: every draw is counted once (ok, diverged, failed, invalid),
 *   the progress callback is called and can stop the run, and the
 *   quantiles of a known sample (R's type 7). */
#include "check.h"
#include "mc_private.h"

#include <pmm/campaign.h>
#include <gsl/gsl_linalg.h>
#include <stdlib.h>
#include <string.h>

#ifndef PMM_SOURCE_DIR
#define PMM_SOURCE_DIR "."
#endif

static const pmm_regress_result *stage_fit(const pmm_fit_stage *s)
{
	return s->final ? s->final : s->sel->step[s->sel->chosen].fit;
}

/* The chosen estimable columns of a stage (design column indices, in the
 * source's order); returns their number. */
static size_t stage_cols(const pmm_fit_stage *st, size_t *col)
{
	const pmm_regress_result *f = stage_fit(st);
	size_t k = 0;
	for (size_t j = 0, q = 0; j < st->design->p; j++) {
		if (!st->chosen[j])
			continue;
		if (!f->coef[q++].aliased)
			col[k++] = j;
	}
	return k;
}

/* The gain G = (X'X)^-1 X'H (kd x ks) of a sequential dynamic stage D on its
 * static stage S, made here from the public API: H is S's chosen terms on
 * harmonic rows built for D's runs with pmm_design_add_harmonic (as the
 * campaign fit builds D's own), and the solve is by normal equations and
 * GSL's Cholesky (the library uses the SVD). */
static double *held_gain(const pmm_campaign_fit *f, const pmm_fit_stage *S, const pmm_fit_stage *D)
{
	size_t scol[128], dcol[128];
	size_t ks = stage_cols(S, scol), kd = stage_cols(D, dcol);
	pmm_term sterm[128];
	for (size_t j = 0; j < ks; j++)
		sterm[j] = S->design->term[scol[j]];
	const pmm_design *d = D->design;
	pmm_design *h = pmm_design_new(D->eq, sterm, ks);
	for (size_t i = 0; i < d->n;) {
		size_t e = i;
		int K = 0, with_mean = d->row[i].kind == 'm';
		while (e < d->n && d->row[e].run == d->row[i].run) {
			if (d->row[e].kind != 'm' && d->row[e].harmonic > K)
				K = d->row[e].harmonic;
			e++;
		}
		CHECK(pmm_design_add_harmonic(h, &f->run[d->row[i].run], d->row[i].run, K, with_mean) == PMM_OK,
		      "held rows of run %d", d->row[i].run);
		i = e;
	}
	CHECK(h->n == d->n, "held rows: %zu for %zu dynamic rows", h->n, d->n);
	gsl_matrix *A = gsl_matrix_calloc(kd, kd), *B = gsl_matrix_calloc(kd, ks);
	for (size_t r = 0; r < d->n && r < h->n; r++)
		for (size_t a = 0; a < kd; a++) {
			double xa = d->X[r * d->p + dcol[a]];
			for (size_t b = 0; b < kd; b++)
				*gsl_matrix_ptr(A, a, b) += xa * d->X[r * d->p + dcol[b]];
			for (size_t b = 0; b < ks; b++)
				*gsl_matrix_ptr(B, a, b) += xa * h->X[r * h->p + b];
		}
	CHECK(gsl_linalg_cholesky_decomp1(A) == GSL_SUCCESS, "dynamic normal matrix");
	double *G = malloc(kd * ks * sizeof *G);
	gsl_vector *x = gsl_vector_alloc(kd);
	for (size_t b = 0; b < ks; b++) {
		gsl_vector_view col = gsl_matrix_column(B, b);
		gsl_linalg_cholesky_solve(A, &col.vector, x);
		for (size_t a = 0; a < kd; a++)
			G[a * ks + b] = gsl_vector_get(x, a);
	}
	gsl_vector_free(x);
	gsl_matrix_free(A);
	gsl_matrix_free(B);
	pmm_design_free(h);
	return G;
}

/* The covariance of the condition's coefficients, in the source's order
 * (X, Y, N, stage by stage, chosen estimable terms), from the fit itself:
 * each stage's s^2 (X'X)^-1, and for a sequential dynamic stage the static
 * stage's covariance carried through the gain: Cov(D, S) = -G S_S and
 * Cov(D) = S_D + G S_S G'. */
static double *fit_covariance(const pmm_campaign_fit *fit, const pmm_fit_condition *fc, size_t n)
{
	double *S = calloc(n * n, sizeof *S);
	size_t off = 0;
	for (int e = 0; e < 3; e++) {
		size_t off_static = off, k_static = 0;
		for (int g = 0; g < fc->nstage[e]; g++) {
			const pmm_regress_result *f = stage_fit(&fc->stage[e][g]);
			size_t idx[128], k = 0;
			for (size_t j = 0; j < f->ncol; j++)
				if (!f->coef[j].aliased)
					idx[k++] = j;
			for (size_t i = 0; i < k; i++)
				for (size_t j = 0; j < k; j++)
					S[(off + i) * n + off + j] =
						f->s * f->s * f->cov_unscaled[idx[i] * f->ncol + idx[j]];
			if (g == 0)
				k_static = k;
			if (g > 0 && k_static > 0 && k > 0) {
				double *G = held_gain(fit, &fc->stage[e][0], &fc->stage[e][g]);
				for (size_t i = 0; i < k; i++)
					for (size_t j = 0; j < k_static; j++) {
						double v = 0;
						for (size_t q = 0; q < k_static; q++)
							v += G[i * k_static + q] * S[(off_static + q) * n + off_static + j];
						S[(off + i) * n + off_static + j] = S[(off_static + j) * n + off + i] = -v;
					}
				for (size_t i = 0; i < k; i++)
					for (size_t j = 0; j < k; j++) {
						double v = 0;
						for (size_t q = 0; q < k_static; q++)
							v += -S[(off + i) * n + off_static + q] * G[j * k_static + q];
						S[(off + i) * n + off + j] += v;
					}
				free(G);
			}
			off += k;
		}
	}
	CHECK(off == n, "covariance order: %zu of %zu coefficients", off, n);
	return S;
}

typedef struct lin {
	const double *a;
	size_t n;
} lin;

static int linear_measure(void *user, const double *coef, double *out)
{
	const lin *l = user;
	double v = 0;
	for (size_t i = 0; i < l->n; i++)
		v += l->a[i] * coef[i];
	out[0] = v;
	return PMM_OK;
}

static void test_linear(const pmm_campaign_fit *f, size_t k)
{
	pmm_mc_source *src;
	pmm_error err = {0};
	CHECK(pmm_mc_source_covariance(f, k, &src, &err) == PMM_OK, "%s", err.text);
	size_t n = pmm_mc_source_ncoef(src);
	double *S = fit_covariance(f, &f->cond[k], n);
	double *a = malloc(n * sizeof *a), mean0 = 0;
	for (size_t i = 0; i < n; i++) {
		double v, se;
		pmm_mc_source_coef(src, i, NULL, NULL, &v, &se);
		a[i] = (i % 3 == 1 ? -1.0 : 1.0) / se; /* every coefficient, in units of its SE */
		mean0 += a[i] * v;
	}
	double var = 0;
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < n; j++)
			var += a[i] * a[j] * S[i * n + j];
	/* the library's matrix is the one made here, cross-stage blocks included */
	double *C = malloc(n * n * sizeof *C), worst = 0;
	size_t ncross = 0;
	CHECK(pmm_mc_source_covariance_matrix(src, C) == PMM_OK, "covariance matrix");
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < n; j++) {
			double scale = sqrt(S[i * n + i] * S[j * n + j]);
			worst = fmax(worst, fabs(C[i * n + j] - S[i * n + j]) / scale);
			ncross += S[i * n + j] != 0 && C[i * n + j] != 0;
		}
	printf("covariance matrix: largest difference %.2g (correlation units), %zu nonzero entries\n", worst,
	       ncross);
	CHECK(worst < 1e-8, "the source's covariance matrix against the one made here: %.3g", worst);
	free(C);
	pmm_mc_opts o;
	pmm_mc_default(&o);
	o.ndraws = 40000;
	o.seed = 7;
	o.nthreads = 2;
	double *x = malloc(o.ndraws * sizeof *x), *w = malloc(o.ndraws * sizeof *w);
	lin l = {a, n};
	CHECK(pmm_mc_run_fn(src, &o, linear_measure, &l, 1, x, NULL) == PMM_OK, "run_fn");
	pmm_mc_stat st;
	pmm_mc_summarise(x, o.ndraws, 1, w, &st);
	double sd = sqrt(var), se_sd = sd / sqrt(2.0 * (o.ndraws - 1)), se_mean = sd / sqrt(o.ndraws);
	printf("linear measure a'b (%zu coefficients, h/T %g): MC mean %.5f sd %.5f; exact %.5f, delta sd %.5f "
	       "(+- %.5f)\n", n, f->cond[k].h_T, st.mean, st.sd, mean0, sd, se_sd);
	CHECK(fabs(st.sd - sd) < 4 * se_sd, "MC sd %.6g vs delta %.6g", st.sd, sd);
	CHECK(fabs(st.mean - mean0) < 4 * se_mean, "MC mean %.6g vs %.6g", st.mean, mean0);
	CHECK(st.n == o.ndraws, "all draws counted");
	free(S);
	free(a);
	free(x);
	free(w);
	pmm_mc_source_free(src);
}

/* The tactical diameter of the model with coefficient j moved by h. */
static double td_of(const pmm_mc_source *src, size_t j, double h, const pmm_sim_config *cfg)
{
	size_t cond;
	pmm_model *m;
	pmm_model_copy_condition(pmm_mc_source_model(src, &cond), 0, &m);
	int eq;
	pmm_term t;
	double v;
	pmm_mc_source_coef(src, j, &eq, &t, &v, NULL);
	pmm_coef c = {.term = t, .value = v + h, .se = NAN, .t = NAN, .source = PMM_SOURCE_FITTED};
	pmm_model_set_coef(m, 0, eq, &c);
	pmm_sim_ship *s;
	pmm_sim_ship_new(m, 0, &s, NULL);
	pmm_sim_manoeuvre man;
	pmm_sim_manoeuvre_default(&man, PMM_SIM_TURN);
	man.heading_end = 180;
	pmm_sim_result r;
	pmm_sim_result_init(&r);
	pmm_sim_run(s, cfg, &man, &r);
	double td = pmm_sim_result_get(&r, "tactical diameter");
	pmm_sim_result_free(&r);
	pmm_sim_ship_free(s);
	pmm_model_free(m);
	return td;
}

static double stat_of(const pmm_mc_manoeuvre *M, const char *name, double *sd)
{
	for (size_t k = 0; k < M->nmeasure; k++)
		if (!strcmp(M->stat[k].name, name)) {
			*sd = M->stat[k].sd;
			return M->stat[k].mean;
		}
	return NAN;
}

static void test_delta_turn(const pmm_campaign_fit *f, size_t k)
{
	pmm_mc_source *src;
	pmm_error err = {0};
	pmm_mc_source_covariance(f, k, &src, &err);
	size_t n = pmm_mc_source_ncoef(src);
	double *S = fit_covariance(f, &f->cond[k], n), *J = malloc(n * sizeof *J);
	pmm_sim_config cfg;
	pmm_sim_config_default(&cfg);
	for (size_t j = 0; j < n; j++) {
		double se;
		pmm_mc_source_coef(src, j, NULL, NULL, NULL, &se);
		double h = 0.5 * se;
		J[j] = (td_of(src, j, h, &cfg) - td_of(src, j, -h, &cfg)) / (2 * h);
	}
	double var = 0;
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < n; j++)
			var += J[i] * J[j] * S[i * n + j];
	pmm_mc_opts o;
	pmm_mc_default(&o);
	o.ndraws = 3000;
	o.nthreads = 2;
	o.nman = 1;
	pmm_sim_manoeuvre_default(&o.man[0], PMM_SIM_TURN);
	o.man[0].heading_end = 180;
	pmm_mc_result *r;
	CHECK(pmm_mc_run(src, &o, &r, &err) == PMM_OK, "%s", err.text);
	double sd = NAN, mean = stat_of(&r->man[0], "tactical diameter", &sd);
	double dsd = sqrt(var), se_sd = dsd / sqrt(2.0 * (o.ndraws - 1));
	printf("tactical diameter (h/T %g): MC %.2f m sd %.3f m; delta method sd %.3f m (+- %.3f sampling)\n",
	       f->cond[k].h_T, mean, sd, dsd, se_sd);
	/* sampling error, and 5 % for what the linearisation leaves out */
	CHECK(fabs(sd - dsd) < 4 * se_sd + 0.05 * dsd, "MC sd %.4g vs delta %.4g", sd, dsd);
	CHECK(r->man[0].n_ok == o.ndraws, "every draw turned: %zu", r->man[0].n_ok);
	pmm_mc_result_free(r);
	free(S);
	free(J);
	pmm_mc_source_free(src);
}

static pmm_mc_result *run_mc(const pmm_mc_source *src, uint64_t seed, int threads, size_t n)
{
	pmm_mc_opts o;
	pmm_mc_default(&o);
	o.ndraws = n;
	o.seed = seed;
	o.nthreads = threads;
	o.keep_values = 1;
	o.man[0].heading_end = 180;
	pmm_mc_result *r = NULL;
	pmm_error err = {0};
	CHECK(pmm_mc_run(src, &o, &r, &err) == PMM_OK, "%s", err.text);
	return r;
}

static int same_result(const pmm_mc_result *a, const pmm_mc_result *b)
{
	for (size_t m = 0; m < a->nman; m++) {
		const pmm_mc_manoeuvre *A = &a->man[m], *B = &b->man[m];
		if (A->nmeasure != B->nmeasure || A->n_ok != B->n_ok || A->n_diverged != B->n_diverged)
			return 0;
		if (memcmp(A->values, B->values, a->ndraws * A->nmeasure * sizeof(double)))
			return 0;
		for (size_t k = 0; k < A->nmeasure; k++)
			if (memcmp(&A->stat[k].mean, &B->stat[k].mean, 6 * sizeof(double)))
				return 0;
	}
	return 1;
}

static void test_determinism(const pmm_mc_source *src, const char *what)
{
	pmm_mc_result *a = run_mc(src, 42, 1, 120), *b = run_mc(src, 42, 2, 120),
		      *c = run_mc(src, 42, 2, 120), *d = run_mc(src, 43, 2, 120);
	if (!a || !b || !c || !d)
		return;
	CHECK(same_result(a, b), "%s: 1 and 2 threads differ", what);
	CHECK(same_result(b, c), "%s: two runs with the same seed differ", what);
	CHECK(!same_result(a, d), "%s: seeds 42 and 43 give the same numbers", what);
	CHECK(a->man[0].n_ok + a->man[0].n_diverged + a->man[0].n_failed + a->n_invalid + a->n_nodraw ==
		      a->ndraws, "%s: every draw counted once", what);
	pmm_mc_result_free(a);
	pmm_mc_result_free(b);
	pmm_mc_result_free(c);
	pmm_mc_result_free(d);
}

static void test_bootstrap(const pmm_campaign *c, const pmm_campaign_fit *f, size_t k)
{
	pmm_mc_source *src;
	pmm_error err = {0};
	CHECK(pmm_mc_source_bootstrap(c, f, k, &src, &err) == PMM_OK, "%s", err.text);
	if (!src)
		return;
	size_t n = pmm_mc_source_ncoef(src);
	int *count = malloc(c->nrun * sizeof *count);
	for (size_t i = 0; i < c->nrun; i++)
		count[i] = 1;
	double *b = malloc(n * sizeof *b), worst = 0;
	CHECK(mc_bootstrap_refit(src, count, b) == PMM_OK, "identity refit");
	for (size_t j = 0; j < n; j++) {
		double v, se;
		pmm_mc_source_coef(src, j, NULL, NULL, &v, &se);
		worst = fmax(worst, fabs(b[j] - v) / se);
	}
	printf("bootstrap, unit multiplicities: largest |b - b_fit| = %.2g SE\n", worst);
	CHECK(worst < 1e-6, "the identity resample reproduces the fit (%.3g SE)", worst);
	test_determinism(src, "bootstrap");
	free(count);
	free(b);
	pmm_mc_source_free(src);
	/* the resampled runs are the fit's own analysis: a campaign the fit is
	 * not of is refused, not silently paired with another's runs */
	pmm_campaign other = *c;
	other.nrun = c->nrun - 1;
	src = NULL;
	CHECK(pmm_mc_source_bootstrap(&other, f, k, &src, &err) == PMM_EINVAL && !src &&
		      strstr(err.text, "not a fit of this campaign"),
	      "a fit of another campaign: %s", err.text);
}

static int progress_calls;
static int stop_at_half(void *user, size_t done, size_t total)
{
	(void)user;
	progress_calls++;
	return done >= total / 2;
}

static void test_bookkeeping(const pmm_campaign_fit *f, size_t k)
{
	pmm_mc_source *src;
	pmm_error err = {0};
	pmm_mc_source_covariance(f, k, &src, &err);
	pmm_mc_opts o;
	pmm_mc_default(&o);
	o.ndraws = 400;
	o.nthreads = 2;
	o.progress = stop_at_half;
	pmm_mc_result *r = NULL;
	CHECK(pmm_mc_run(src, &o, &r, &err) == PMM_EFAILED && !r, "the callback stops the run");
	CHECK(progress_calls > 0, "progress called");
	/* a covariance 10^5 times too large (standard errors 316 times): some draws
	 * must go wrong, and be counted (400 was enough before the revised eta rows
	 * of the reference model made its turns settle) */
	pmm_mc_source_scale(src, 1e5);
	o.progress = NULL;
	o.ndraws = 200;
	CHECK(pmm_mc_run(src, &o, &r, &err) == PMM_OK, "%s", err.text);
	if (r) {
		size_t bad = 0;
		for (size_t m = 0; m < r->nman; m++) {
			const pmm_mc_manoeuvre *M = &r->man[m];
			CHECK(M->n_ok + M->n_diverged + M->n_failed + r->n_invalid == r->ndraws,
			      "counts add up: %zu %zu %zu %zu", M->n_ok, M->n_diverged, M->n_failed, r->n_invalid);
			CHECK(M->stat[0].n == M->n_ok, "statistics over the completed draws only");
			bad += M->n_diverged + M->n_failed;
			if (M->n_diverged + M->n_failed)
				CHECK(M->first_problem[0], "the first problem is named");
			printf("x1e5 covariance, %s: %zu ok, %zu diverged, %zu failed, %zu invalid; %s\n",
			       pmm_sim_kind_name(M->man.kind), M->n_ok, M->n_diverged, M->n_failed, r->n_invalid,
			       M->first_problem);
		}
		CHECK(bad + r->n_invalid > 0, "wild draws are reported");
		pmm_mc_result_free(r);
	}
	pmm_mc_source_free(src);
}

static void test_quantiles(void)
{
	double x[101], w[101];
	for (int i = 0; i < 101; i++)
		x[i] = 100 - i;
	x[50] = NAN; /* ignored: 100 values 0..100 without 50 */
	pmm_mc_stat st;
	pmm_mc_summarise(x, 101, 1, w, &st);
	/* R: quantile(c(0:49, 51:100), c(.025, .975)) = 2.475, 97.525 */
	CHECK(st.n == 100, "n");
	CHECK_NEAR(st.q025, 2.475, 1e-12);
	CHECK_NEAR(st.q975, 97.525, 1e-12);
	CHECK_NEAR(st.mean, 50.0, 1e-12);
	pmm_mc_rng r1, r2;
	pmm_mc_rng_init(&r1, 5, 9);
	pmm_mc_rng_init(&r2, 5, 9);
	int same = 1;
	for (int i = 0; i < 100; i++)
		same &= pmm_mc_rng_next(&r1) == pmm_mc_rng_next(&r2);
	CHECK(same, "a stream is a function of (seed, stream)");
}

int main(void)
{
	test_quantiles();
	pmm_campaign *c;
	pmm_error err = {0};
	const char *path = PMM_SOURCE_DIR "/testdata/esso-osaka/campaign/campaign.ini";
	if (pmm_campaign_read(path, &c, &err) != PMM_OK) {
		fprintf(stderr, "%s: %s\n", path, err.text);
		return 1;
	}
	pmm_campaign_fit_opts fo;
	pmm_campaign_fit_default(&fo);
	pmm_campaign_fit *f;
	CHECK(pmm_campaign_fit_run(c, &fo, &f, &err) == PMM_OK, "%s", err.text);
	size_t k = 0; /* deep water */
	while (k + 1 < f->ncond && fabs(f->cond[k].h_T - 11.9) > 1e-6)
		k++;
	test_linear(f, k);
	test_delta_turn(f, k);
	pmm_mc_source *src;
	pmm_mc_source_covariance(f, k, &src, &err);
	test_determinism(src, "covariance");
	pmm_mc_source_free(src);
	test_bootstrap(c, f, k);
	test_bookkeeping(f, k);
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
	printf("%d passed, %d failed\n", check_passed_, check_failed_);
	return check_failed_ ? 1 : 0;
}
