/* The precision (type A, ISO GUM 4.2) of the derivatives in closed form.
 * Each stage's coefficients are linear in its responses, b = A y with
 * A = (X'X)^-1 X' on the chosen columns, so Cov(b) = A W A' with W the
 * responses' variances: the regression's s^2 for every row (then Cov(b) =
 * s^2 (X'X)^-1, the fit's own), or, for the rows of a mode with repeat runs,
 * the variance the repeats show (pooled over the repeat groups, per mode,
 * equation and harmonic component). In the sequential procedure the dynamic
 * stage was fitted with the static terms held, b_D = A_D (y_D - H b_S), so
 * Cov(b_D) = A_D W_D A_D' + G Cov(b_S) G' and Cov(b_D, b_S) = -G Cov(b_S),
 * G = A_D H: the static stage's precision reaches the dynamic one, as in the
 * covariance draws of pmm mc (lib/mc_source.c). */
#include "uncertainty_private.h"

#include <pmm/mode.h>
#include <pmm/repeats.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NSLOT (2 * PMM_HARMONICS_MAX + 1)

typedef struct pooled {
	double ss[PMM_MODE_COUNT][3][NSLOT], dof[PMM_MODE_COUNT][3][NSLOT];
	double ssc[PMM_MODE_COUNT][PMM_UNC_NCOMP], dofc[PMM_MODE_COUNT][PMM_UNC_NCOMP];
} pooled;

static const pmm_fourier *force_fit(const pmm_run_result *r, int eq)
{
	return eq == PMM_EQ_X ? &r->fx : eq == PMM_EQ_Y ? &r->fy : &r->fn_;
}

/* The response of a row: slot 0 the mean, 2k-1 cos k, 2k sin k. */
static double response(const pmm_run_result *r, int eq, int slot)
{
	double comp[PMM_UNC_NCOMP];
	if (!pmm_mode_is_dynamic(r->mode)) {
		unc_components(r, comp);
		return comp[3 * eq];
	}
	const pmm_fourier *f = force_fit(r, eq);
	if (slot == 0)
		return f->c0;
	int k = (slot + 1) / 2;
	return slot % 2 ? f->a[k] : f->b[k];
}

static int row_slot(const pmm_row_info *ri)
{
	return ri->kind == 'm' ? 0 : ri->kind == 'c' ? 2 * ri->harmonic - 1 : 2 * ri->harmonic;
}

/* Sums of squares about each repeat group's mean, pooled. */
static size_t pool(const unc_eng *E, pooled *pl, pmm_error *err, int *st)
{
	memset(pl, 0, sizeof *pl);
	*st = PMM_OK;
	size_t *group = malloc((E->nrun ? E->nrun : 1) * sizeof *group);
	if (!group) {
		*st = pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
		return 0;
	}
	pmm_repeat_tol tol;
	pmm_repeats_tol_default(&tol);
	size_t ng = pmm_repeats_find(E->c, &tol, E->used, group);
	const pmm_run_result *res = E->fit->run;
	for (size_t g = 0; g < E->nrun; g++) {
		if (group[g] != g || !E->used[g])
			continue;
		size_t m = 0;
		for (size_t i = g; i < E->nrun; i++)
			m += group[i] == g;
		const int mode = pmm_mode_index(res[g].mode);
		if (m < 2 || mode < 0)
			continue;
		const int K = pmm_mode_is_dynamic(res[g].mode) ? res[g].fx.K : 0;
		for (int eq = 0; eq < 3; eq++)
			for (int slot = 0; slot <= 2 * K; slot++) {
				double mean = 0, ss = 0;
				for (size_t i = g; i < E->nrun; i++)
					if (group[i] == g)
						mean += response(&res[i], eq, slot) / (double)m;
				for (size_t i = g; i < E->nrun; i++)
					if (group[i] == g) {
						double d = response(&res[i], eq, slot) - mean;
						ss += d * d;
					}
				pl->ss[mode][eq][slot] += ss;
				pl->dof[mode][eq][slot] += (double)(m - 1);
			}
		for (int c = 0; c < PMM_UNC_NCOMP; c++) {
			double mean = 0, ss = 0, v[PMM_UNC_NCOMP];
			for (size_t i = g; i < E->nrun; i++)
				if (group[i] == g) {
					unc_components(&res[i], v);
					mean += v[c] / (double)m;
				}
			for (size_t i = g; i < E->nrun; i++)
				if (group[i] == g) {
					unc_components(&res[i], v);
					ss += (v[c] - mean) * (v[c] - mean);
				}
			pl->ssc[mode][c] += ss;
			pl->dofc[mode][c] += (double)(m - 1);
		}
	}
	free(group);
	return ng;
}

/* A = (X'X)^-1 X' on the chosen columns (k x n) of a stage. */
static double *stage_gain(const pmm_fit_stage *fs, size_t *kout)
{
	const pmm_design *D = fs->design;
	const pmm_regress_result *r = pmm_campaign_fit_stage_result(fs);
	size_t cols[PMM_FIT_MAX_TERMS], k = 0;
	for (size_t j = 0; j < D->p; j++)
		if (fs->chosen[j])
			cols[k++] = j;
	*kout = k;
	double *A = calloc(k * D->n + 1, sizeof *A);
	if (!A)
		return NULL;
	for (size_t a = 0; a < k; a++)
		for (size_t i = 0; i < D->n; i++) {
			double v = 0;
			for (size_t b = 0; b < k; b++)
				v += r->cov_unscaled[a * k + b] * D->X[i * D->p + cols[b]];
			A[a * D->n + i] = v;
		}
	return A;
}

/* The static terms held[0..kh) on the rows of dynamic design D (n x kh). */
static double *held_on_rows(const unc_eng *E, const pmm_design *D, const pmm_term *held, size_t kh)
{
	pmm_design *h = pmm_design_new(D->eq, held, kh);
	if (!h)
		return NULL;
	int st = PMM_OK;
	for (size_t i = 0; st == PMM_OK && i < D->n;) {
		int run = D->row[i].run;
		size_t j = i;
		while (j < D->n && D->row[j].run == run)
			j++;
		int K = (int)(j - i - 1) / 2;
		st = pmm_design_add_harmonic(h, &E->fit->run[run], run, K, 1);
		i = j;
	}
	double *H = NULL;
	if (st == PMM_OK && h->n == D->n && (H = malloc(D->n * kh * sizeof *H)))
		memcpy(H, h->X, D->n * kh * sizeof *H);
	pmm_design_free(h);
	return H;
}

/* Cov of one stage's chosen coefficients from its rows' variances. */
static void stage_cov(const unc_eng *E, const pmm_fit_stage *fs, const double *A, size_t k,
		      const pooled *pl, int use_rep, double *C)
{
	const pmm_design *D = fs->design;
	const pmm_regress_result *r = pmm_campaign_fit_stage_result(fs);
	/* the variance the fit's own SEs use: s^2, or the repeats' pure error
	 * where it was the larger (pmm/pureerror.h) */
	const double s2 = fs->pe.used ? fs->pe.var : r->s * r->s;
	const int joint = !strcmp(fs->name, "joint");
	for (size_t a = 0; a < k * k; a++)
		C[a] = 0;
	for (size_t i = 0; i < D->n; i++) {
		double w = s2;
		if (use_rep && !joint) {
			int mode = pmm_mode_index(E->fit->run[D->row[i].run].mode), slot = row_slot(&D->row[i]);
			if (mode >= 0 && pl->dof[mode][D->eq][slot] > 0)
				w = pl->ss[mode][D->eq][slot] / pl->dof[mode][D->eq][slot];
		}
		for (size_t a = 0; a < k; a++)
			for (size_t b = 0; b < k; b++)
				C[a * k + b] += A[a * D->n + i] * A[b * D->n + i] * w;
	}
}

/* The condition's precision covariance P (nc x nc). */
static int cond_precision(const unc_eng *E, size_t cond, const pooled *pl, int use_rep, double *P)
{
	const pmm_fit_condition *fc = &E->fit->cond[cond];
	const size_t nc = E->nc[cond];
	size_t q = 0;
	for (int e = 0; e < 3; e++) {
		size_t hq = 0, hk = 0;          /* the held static stage: offset, size */
		const pmm_fit_stage *hs = NULL;
		for (int s = 0; s < fc->nstage[e]; s++) {
			const pmm_fit_stage *fs = &fc->stage[e][s];
			size_t k;
			double *A = stage_gain(fs, &k);
			double *C = malloc((k * k + 1) * sizeof *C);
			if (!A || !C) {
				free(A);
				free(C);
				return PMM_ENOMEM;
			}
			stage_cov(E, fs, A, k, pl, use_rep, C);
			for (size_t a = 0; a < k; a++)
				for (size_t b = 0; b < k; b++)
					P[(q + a) * nc + q + b] = C[a * k + b];
			int st = PMM_OK;
			if (!strcmp(fs->name, "dynamic") && hs && hk > 0) {
				pmm_term held[PMM_FIT_MAX_TERMS];
				size_t m = 0;
				for (size_t j = 0; j < hs->design->p; j++)
					if (hs->chosen[j])
						held[m++] = hs->design->term[j];
				const pmm_design *D = fs->design;
				double *H = held_on_rows(E, D, held, hk);
				double *G = calloc(k * hk + 1, sizeof *G);
				if (!H || !G)
					st = PMM_ENOMEM;
				for (size_t a = 0; !st && a < k; a++)
					for (size_t b = 0; b < hk; b++) {
						double v = 0;
						for (size_t i = 0; i < D->n; i++)
							v += A[a * D->n + i] * H[i * hk + b];
						G[a * hk + b] = v;
					}
				/* GS = G Cov(b_S); Cov(D,S) = -GS; Cov(D) += GS G' */
				for (size_t a = 0; !st && a < k; a++)
					for (size_t b = 0; b < hk; b++) {
						double v = 0;
						for (size_t c = 0; c < hk; c++)
							v += G[a * hk + c] * P[(hq + c) * nc + hq + b];
						P[(q + a) * nc + hq + b] = -v;
						P[(hq + b) * nc + q + a] = -v;
					}
				for (size_t a = 0; !st && a < k; a++)
					for (size_t b = 0; b < k; b++) {
						double v = 0;
						for (size_t c = 0; c < hk; c++)
							v += -P[(q + a) * nc + hq + c] * G[b * hk + c];
						P[(q + a) * nc + q + b] += v;
					}
				free(H);
				free(G);
			}
			if (strcmp(fs->name, "dynamic")) {
				hs = fs;
				hq = q;
				hk = k;
			}
			free(A);
			free(C);
			if (st != PMM_OK)
				return st;
			q += k;
		}
	}
	return PMM_OK;
}

int unc_precision(const unc_eng *E, double **P, double *prun, int *method, size_t *ngroups,
		  pmm_error *err)
{
	pooled *pl = malloc(sizeof *pl);
	if (!pl)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	int st;
	*ngroups = pool(E, pl, err, &st);
	const int use_rep = E->sp->repeats && *ngroups > 0;
	*method = use_rep ? PMM_UNC_PREC_REPEATS : PMM_UNC_PREC_REGRESSION;
	for (size_t k = 0; st == PMM_OK && k < E->ncond; k++)
		if (E->nc[k] > 0 && (st = cond_precision(E, k, pl, use_rep, P[k])) != PMM_OK)
			st = pmm_error_set(err, st, NULL, 0, 0, "out of memory");
	for (size_t i = 0; st == PMM_OK && i < E->nrun; i++) {
		if (!E->used[i])
			continue;
		const pmm_run_result *r = &E->fit->run[i];
		const pmm_component *c[3] = {&r->X, &r->Y, &r->N};
		const int mode = pmm_mode_index(r->mode);
		for (int j = 0; j < 3; j++) {
			const double se[3] = {c[j]->se_mean, c[j]->se_in, c[j]->se_out};
			for (int m = 0; m < 3; m++) {
				int ci = 3 * j + m;
				double v = se[m];
				if (use_rep && mode >= 0 && pl->dofc[mode][ci] > 0)
					v = sqrt(pl->ssc[mode][ci] / pl->dofc[mode][ci]);
				prun[i * PMM_UNC_NCOMP + ci] = v;
			}
		}
	}
	free(pl);
	return st;
}
