/* pmm/design.h: design matrices of the PMM test modes A-F.
 *
 * For one equation (X, Y or N) and a list of terms of the term algebra, the
 * observations of runs become rows: one column per term, the response the
 * measured X', Y' or N' (prime system, as pmm_analysis_run gives them).
 * Three kinds of rows (docs/design-matrices.md):
 * - steady rows (modes A, B, and the mean of any run): one row per run, the
 *   terms at the run's mean state against the mean force;
 * - harmonic rows (modes C-F): per run the mean, cos(k wt) and sin(k wt)
 *   components (k = 1..K) of each term over the measured cycle, against the
 *   same components of the force. The components of a term are computed by
 *   quadrature of the term over the cycle rebuilt from the fitted motion
 *   (a numerical describing function: the first harmonic of v'^3 is
 *   3/4 v'a^3, that of v'|v'| is 8/(3 pi) v'a^2, and so on for any term);
 * - time rows: one row per sample, the terms at the sample's kinematics
 *   against the logged force (inertia removed as the campaign says), or the
 *   force rebuilt from its first K harmonics on an even grid of the cycle.
 * The matrix is row-major, n rows by p columns, grown as rows are added. */
#ifndef PMM_DESIGN_H
#define PMM_DESIGN_H

#include <pmm/condition.h>
#include <pmm/analysis.h>
#include <pmm/campaign.h>
#include <pmm/term.h>

/* Quadrature points per cycle for the harmonic components of a term. The
 * trapezoidal rule is exact for trigonometric polynomials of degree below
 * this; a term with a kink (a bare |v|) converges as J^-2 (about 1e-6
 * relative here), one with a jump in its second derivative (v|v|) as J^-3
 * (about 1e-9). */
#define PMM_DESIGN_QUADRATURE 2048

/* What a row is. */
typedef struct pmm_row_info {
	int run;        /* index of the run result it came from */
	char kind;      /* 'm' mean/steady, 'c' cosine, 's' sine, 't' time sample */
	int harmonic;   /* k for 'c' and 's' */
	double t;       /* time of a 't' row, s */
	double se;      /* standard error of the response (0: unknown), for weighting */
} pmm_row_info;

typedef struct pmm_design {
	int eq;                /* PMM_EQ_X, PMM_EQ_Y or PMM_EQ_N */
	size_t p;              /* columns */
	pmm_term *term;        /* term[j] of column j */
	char **name;           /* canonical term strings */
	size_t n, cap;         /* rows, allocated rows */
	double *X;             /* n x p, row-major */
	double *y;             /* n */
	pmm_row_info *row;     /* n */
	int named;             /* 1: a table design (pmm_design_read_table): the columns
				  are the products of table columns named by name[], not
				  terms of the term algebra; term[] is unused (all 0) */
} pmm_design;

/* A new, empty design for equation eq and terms[0..p). Returns NULL when out
 * of memory or p == 0. Free with pmm_design_free. */
pmm_design *pmm_design_new(int eq, const pmm_term *terms, size_t p);
void pmm_design_free(pmm_design *d);

/* The prime-system state of a run at time t (s) of its fitted motion (for
 * steady runs: the constant state). u is the term algebra's surge
 * perturbation u/U - 1 against the run's mean carriage speed U. */
void pmm_design_state(const pmm_run_result *r, double t, pmm_state *s);

/* One steady row: the terms at the run's mean state, the mean force. For
 * dynamic runs this is the mean row of the harmonic rows. */
int pmm_design_add_steady(pmm_design *d, const pmm_run_result *r, int run_index);

/* Harmonic rows of a dynamic run: the mean row when with_mean, then cos and
 * sin rows of harmonics 1..K (K at most the run's fitted K). */
int pmm_design_add_harmonic(pmm_design *d, const pmm_run_result *r, int run_index, int K,
			    int with_mean);

/* Time rows rebuilt from the fits: npp evenly spaced instants per cycle, the
 * force from its first K harmonics (and mean). */
int pmm_design_add_rebuilt(pmm_design *d, const pmm_run_result *r, int run_index, int K,
			   int npp);

/* Time rows from the log itself: re-reads and re-analyses run r of campaign
 * c (pmm_analysis_run_samples) and adds one row per sample of the analysis
 * window. res receives the run's result. */
int pmm_design_add_samples(pmm_design *d, const pmm_campaign *c, const pmm_run *r,
			   int run_index, pmm_run_result *res, pmm_error *err);

/* The kinds of rows of the dynamic runs (modes C-F); steady runs always give
 * their one steady row. */
typedef enum pmm_rows_kind {
	PMM_ROWS_HARMONIC = 0, /* mean, cos and sin components (pmm_design_add_harmonic) */
	PMM_ROWS_REBUILT,      /* time rows rebuilt from the harmonics (pmm_design_add_rebuilt) */
	PMM_ROWS_SAMPLES,      /* every logged sample (pmm_design_add_samples) */
	PMM_ROWS_KIND_COUNT
} pmm_rows_kind;
/* "harmonic", "rebuilt", "samples" (pmm fit --rows): _parse gives the kind
 * (-1 if unknown), _name the kind's name (NULL out of range). */
int pmm_design_rows_kind_parse(const char *s);
const char *pmm_design_rows_kind_name(int kind);

/* Which runs and rows pmm_design_add_runs adds. */
typedef struct pmm_rows_opts {
	pmm_rows_kind kind;
	int K;              /* harmonics of harmonic and rebuilt rows (>= 1); a run
			       fitted with fewer gives the ones it has */
	int npp;            /* rebuilt rows: instants per cycle (> 0) */
	const char *modes;  /* only runs of these modes (e.g. "CDE"); NULL: all */
	int steady;         /* add the rows of steady runs (A, B) */
	int dynamic;        /* add the rows of dynamic runs (C-F) */
	const pmm_run_result *member; /* nres results whose flags and condition decide
				   which runs enter (a refit on perturbed results
				   keeps the original's runs); NULL: res itself */
} pmm_rows_opts;

/* Defaults: harmonic rows, K 1, 32 instants per cycle, every mode, steady
 * and dynamic runs. */
void pmm_design_rows_default(pmm_rows_opts *o);

/* The one way regression rows are built from analysed runs (pmm fit and the
 * campaign fit both use it): adds to d the rows of every run res[i] (i <
 * nres) that is not flagged, lies in the condition (h_T, fn)
 * (pmm_condition_has_run) and passes o's filters; the rows carry i as their
 * run index. Campaign c is needed for PMM_ROWS_SAMPLES (it re-reads the
 * logs) and may be NULL otherwise. *nruns (if not NULL) receives the number
 * of runs whose rows were added, *K_used (if not NULL) the smallest number of
 * harmonics used in a dynamic run (o->K, or less where a run has fewer; 0
 * without dynamic runs). Returns PMM_OK, or PMM_EINVAL (bad options),
 * PMM_ENOMEM, or a reading error of PMM_ROWS_SAMPLES, always with err
 * filled. */
int pmm_design_add_runs(pmm_design *d, const pmm_campaign *c, const pmm_run_result *res, size_t nres,
			double h_T, double fn, const pmm_rows_opts *o, size_t *nruns, int *K_used,
			pmm_error *err);

/* Longest table column name pmm_design_read_table accepts, with its NUL. */
#define PMM_TABLE_NAME_MAX 64

/* A design from any CSV table of named columns (header row first; comma,
 * semicolon or tab; '#' comment lines and blank lines skipped), for fitting
 * a regression that is not a campaign's (a steady-force table, a textbook
 * data set, the rows pmm fit --write-rows wrote): the response is column
 * `response`; terms is a list of columns separated by blanks, each a column
 * name, a product of column names joined by '*' (`x1*x2`, `x*x`), or the
 * constant `0` (a column of ones; it is the intercept of centred
 * statistics). A token that is itself a column name is that column, even if
 * it holds a '*'. Every row must give a number in the response and in each
 * column the terms use (other columns may hold anything); rows carry their
 * 0-based data row index as their run index and kind 'm'. On PMM_OK *out is
 * a new design (named = 1, eq PMM_EQ_NONE) the caller frees; else NULL and
 * err says where: PMM_EIO, PMM_EPARSE (line and column of a cell that is not
 * a number, a ragged row), PMM_ENOTFOUND (a column not in the header),
 * PMM_EINVAL (an empty or too long term list), PMM_ENOMEM. */
int pmm_design_read_table(const char *path, const char *response, const char *terms,
			  pmm_design **out, pmm_error *err);

/* Appends a row given directly: x[0..p) against y. */
int pmm_design_add_row(pmm_design *d, const double *x, double y, pmm_row_info info);

/* The column of the constant term `0` when it can serve as the intercept
 * (centred statistics): its column is constant and non-zero, as in steady
 * rows; in harmonic rows it is 1 in the mean rows and 0 in the cos and sin
 * rows, so it is no intercept there. -1 otherwise. */
int pmm_design_intercept(const pmm_design *d);

/* The harmonic components of one term over the cycle of run r: mean, a[k]
 * (cos) and b[k] (sin) for k = 1..K. */
void pmm_design_term_harmonics(const pmm_run_result *r, const pmm_term *t, int K, double *mean,
			       double *a, double *b);

/* The harmonic components of terms t[0..n) over the cycle of run r, the
 * cycle built once: out[j (2K+1) + 0] the mean of term j, out[.. + 2k - 1]
 * its cos(k wt) and out[.. + 2k] its sin(k wt) component, k = 1..K: the
 * numbers and the row order of pmm_design_add_harmonic. PMM_OK, PMM_EINVAL,
 * PMM_ENOMEM. */
int pmm_design_terms_harmonics(const pmm_run_result *r, const pmm_term *t, size_t n, int K,
				double *out);

#endif
