/* NIST StRD linear regression (Norris, Pontius, NoInt1, NoInt2, Filip,
 * Longley, Wampler1-5): both least-squares engines against the certified
 * coefficients, their standard deviations, the residual SD and R^2, scored
 * by the log relative error LRE = -log10(|q - c| / |c|), or -log10|q| when
 * c = 0 (Wampler1/2 are exact fits), capped at 15 as NIST's own digits.
 * Required: 9 digits everywhere, except Filip (7 dense; the sparse engine's
 * floor is stated at its check). Prints the worst LRE per dataset. */
#include "check.h"

#include <pmm/regress.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXN 100
#define MAXP 12

/* One dataset as read from testdata/nist/<name>.dat (format in README). */
typedef struct nist {
	char name[32];
	char model[16];      /* linear | polynomial | nointercept */
	int k;               /* predictors (linear) or degree (polynomial) */
	int n;
	int ncoef;
	double coef[MAXP], sd[MAXP];
	double sdres, r2, rss, f;
	double x[MAXN][MAXP]; /* raw predictors, one for polynomials */
	double y[MAXN];
} nist;

static int read_nist(const char *path, nist *d)
{
	FILE *f = fopen(path, "r");
	if (!f)
		return -1;
	memset(d, 0, sizeof *d);
	char line[512];
	int in_data = 0, row = 0, ok = 1;
	while (ok && fgets(line, sizeof line, f)) {
		if (line[0] == '#' || line[0] == '\n')
			continue;
		if (!in_data) {
			int j;
			double v, s;
			if (sscanf(line, "dataset %31s", d->name) == 1) continue;
			if (sscanf(line, "model %15s %d", d->model, &d->k) == 2) continue;
			if (sscanf(line, "observations %d", &d->n) == 1) continue;
			if (sscanf(line, "coef %d %lf %lf", &j, &v, &s) == 3) {
				ok = j >= 0 && j < MAXP && d->ncoef < MAXP;
				if (ok) {
					d->coef[d->ncoef] = v;
					d->sd[d->ncoef++] = s;
				}
				continue;
			}
			if (sscanf(line, "residual_sd %lf", &d->sdres) == 1) continue;
			if (sscanf(line, "r_squared %lf", &d->r2) == 1) continue;
			if (sscanf(line, "residual_ss %lf", &d->rss) == 1) continue;
			if (sscanf(line, "f_statistic %lf", &d->f) == 1) continue;
			if (strncmp(line, "data", 4) == 0) { in_data = 1; continue; }
			ok = 0;
			continue;
		}
		int nx = strcmp(d->model, "polynomial") == 0 ? 1 : d->k;
		char *at = line, *end;
		ok = row < MAXN;
		for (int j = 0; ok && j < nx; j++) {
			d->x[row][j] = strtod(at, &end);
			ok = end != at;
			at = end;
		}
		if (ok) {
			d->y[row] = strtod(at, &end);
			ok = end != at;
		}
		row++;
	}
	fclose(f);
	return ok && row == d->n && d->n > 0 ? 0 : -1;
}

/* The design of the certified model, row-major, and its width. */
static size_t design(const nist *d, double *X, int *has_intercept)
{
	int poly = strcmp(d->model, "polynomial") == 0;
	int noint = strcmp(d->model, "nointercept") == 0;
	size_t p = (size_t)d->k + (noint ? 0 : 1);
	*has_intercept = !noint;
	for (int i = 0; i < d->n; i++) {
		double *row = X + (size_t)i * p;
		size_t c = 0;
		if (!noint)
			row[c++] = 1.0;
		for (int j = 0; j < d->k; j++)
			row[c++] = poly ? pow(d->x[i][0], j + 1) : d->x[i][j];
	}
	return p;
}

static double lre(double q, double c)
{
	double e = c == 0.0 ? fabs(q) : fabs(q - c) / fabs(c);
	if (e == 0.0)
		return 15.0;
	double l = -log10(e);
	return l > 15.0 ? 15.0 : l;
}

/* Worst LRE over coefficients, SDs, residual SD and R^2; the worst of
 * the coefficients alone in *wb. */
static double score(const nist *d, const pmm_regress_result *r,
		    const char *engine, double need, double *wb)
{
	double worst = 15.0;
	*wb = 15.0;
	for (int j = 0; j < d->ncoef; j++) {
		double lb = lre(r->coef[j].value, d->coef[j]);
		double ls = lre(r->coef[j].se, d->sd[j]);
		CHECK(lb >= need, "%s %s B%d = %.15g (certified %.15g): LRE %.2f",
		      d->name, engine, j, r->coef[j].value, d->coef[j], lb);
		CHECK(ls >= need, "%s %s SD(B%d) = %.15g (certified %.15g): LRE %.2f",
		      d->name, engine, j, r->coef[j].se, d->sd[j], ls);
		worst = fmin(worst, fmin(lb, ls));
		*wb = fmin(*wb, lb);
	}
	double lsd = lre(r->s, d->sdres), lr2 = lre(r->r2, d->r2);
	CHECK(lsd >= need, "%s %s residual SD %.15g (certified %.15g): LRE %.2f",
	      d->name, engine, r->s, d->sdres, lsd);
	CHECK(lr2 >= need, "%s %s R^2 %.15g (certified %.15g): LRE %.2f",
	      d->name, engine, r->r2, d->r2, lr2);
	return fmin(worst, fmin(lsd, lr2));
}

/* The ANOVA figures NIST also certifies: RSS and F, to 8 digits (the
 * exact fits have RSS 0 and F infinite; F is then checked as huge). */
static void check_anova(const nist *d, const pmm_regress_result *r,
			const char *engine)
{
	if (d->rss == 0.0) {
		CHECK(r->rss <= 1e-15 * r->tss, "%s %s RSS %g", d->name, engine, r->rss);
		CHECK(r->f > 1e20, "%s %s F %g", d->name, engine, r->f);
		return;
	}
	CHECK(lre(r->rss, d->rss) >= 8, "%s %s RSS %.15g vs %.15g", d->name,
	      engine, r->rss, d->rss);
	CHECK(lre(r->f, d->f) >= 8, "%s %s F %.15g vs %.15g", d->name, engine,
	      r->f, d->f);
}

static const char *const datasets[] = {
	"Norris", "Pontius", "NoInt1", "NoInt2", "Filip", "Longley",
	"Wampler1", "Wampler2", "Wampler3", "Wampler4", "Wampler5"
};

/* Digits the sparse engine must reach on Filip: SuiteSparseQR's Householder
 * QR on the scaled columns, without GSL's pivoting. Stated, not hoped. */
#define SPARSE_FILIP_NEED 7.0

static void run(const char *name)
{
	char path[512];
	snprintf(path, sizeof path, "%s/testdata/nist/%s.dat", PMM_SOURCE_DIR, name);
	static nist d;
	if (read_nist(path, &d) != 0) {
		CHECK(0, "cannot read %s", path);
		return;
	}
	static double X[MAXN * MAXP];
	pmm_regress_input in = {0};
	in.n = (size_t)d.n;
	in.p = design(&d, X, &in.has_intercept);
	in.X = X;
	in.y = d.y;
	CHECK((int)in.p == d.ncoef, "%s: %zu columns, %d certified", name, in.p, d.ncoef);
	double need = strcmp(name, "Filip") == 0 ? 7.0 : 9.0;

	pmm_regress_result *rd = NULL, *rs = NULL;
	pmm_error err = {0};
	int st = pmm_regress_dense(&in, &rd, &err);
	CHECK(st == PMM_OK, "%s dense: %s (rank %zu)", name, err.text,
	      rd ? rd->rank : 0);
	double wd = NAN, ws = NAN, bd = NAN, bs = NAN;
	if (st == PMM_OK) {
		wd = score(&d, rd, "dense", need, &bd);
		check_anova(&d, rd, "dense");
		CHECK(rd->convention == (in.has_intercept ? PMM_REGRESS_CENTRED
							  : PMM_REGRESS_UNCENTRED),
		      "%s convention", name);
		/* The refinement rule (docs/statistics.md): refined where
		 * eps (cond + cond^2 |r| / |X b|) > 1e-13, which the
		 * polynomial sets and Longley reach and the others do not. */
		int want = strcmp(name, "Filip") == 0 || strcmp(name, "Longley") == 0 ||
			   strncmp(name, "Wampler", 7) == 0;
		CHECK(rd->refined == want, "%s: refined %d, the rule says %d (cond %.3g)", name,
		      rd->refined, want, rd->cond);
	}
	/* NO_REFINE overrides the rule, ALWAYS_REFINE refines the easy sets
	 * too, and both still meet the digits of the set. */
	static const unsigned flags[2] = {PMM_REGRESS_NO_REFINE, PMM_REGRESS_ALWAYS_REFINE};
	for (int f = 0; f < 2; f++) {
		in.flags = flags[f];
		pmm_regress_result *ru = NULL;
		if (pmm_regress_dense(&in, &ru, NULL) == PMM_OK) {
			double wu = 15.0;
			for (int j = 0; j < d.ncoef; j++)
				wu = fmin(wu, lre(ru->coef[j].value, d.coef[j]));
			printf("%-9s %s: coefficients %.2f digits\n", name,
			       f ? "always refined" : "unrefined", wu);
			CHECK(ru->refined == f, "%s: flags %u, refined %d", name, flags[f], ru->refined);
			if (f == 0 && strcmp(name, "Wampler5") == 0)
				CHECK(wu < 9.0, "Wampler5 unrefined: %.2f digits, so the rule "
				      "must refine it", wu);
			if (f == 1)
				CHECK(wu >= need, "%s always refined: %.2f digits", name, wu);
		}
		pmm_regress_result_free(ru);
	}
	in.flags = 0;

	pmm_regress_csc *A = NULL;
	CHECK(pmm_regress_csc_from_dense(X, in.n, in.p, &A) == PMM_OK, "%s csc", name);
	in.A = A;
	st = pmm_regress_sparse(&in, &rs, &err);
	CHECK(st == PMM_OK, "%s sparse: %s (rank %zu)", name, err.text,
	      rs ? rs->rank : 0);
	if (st == PMM_OK) {
		double sneed = strcmp(name, "Filip") == 0 ? SPARSE_FILIP_NEED : 9.0;
		ws = score(&d, rs, "sparse", sneed, &bs);
		check_anova(&d, rs, "sparse");
	}
	printf("%-9s worst LRE: dense %5.2f (B %5.2f)  sparse %5.2f (B %5.2f)  need %.0f  rank %zu/%zu  cond %.3g\n",
	       name, wd, bd, ws, bs, need, rd ? rd->rank : 0, in.p, rd ? rd->cond : NAN);
	pmm_regress_result_free(rd);
	pmm_regress_result_free(rs);
	pmm_regress_csc_free(A);
}

int main(void)
{
	for (size_t i = 0; i < sizeof datasets / sizeof datasets[0]; i++)
		run(datasets[i]);
	return CHECK_DONE();
}
