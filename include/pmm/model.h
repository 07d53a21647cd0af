/* pmm/model.h: a manoeuvring model (hydrodynamic coefficients and mass
 * properties per test condition), its CSV file, and its fast evaluation.
 *
 * A model holds one or several conditions, each keyed by (h/T, Fn, regime).
 * A condition holds, for each equation X, Y, N, a list of coefficients on
 * terms of the term algebra (pmm/term.h), including the added-mass terms
 * (X'u. is the term `u.` of X, Y'v. the term `v.` of Y ...), plus the mass
 * properties m', I'z, x'G and the approach speed U0. Only hydrodynamic
 * coefficients are stored: the rigid-body terms of the equations of motion
 * (m' u., m' v'r', m' r' in Y, I'z r. ...) come from the mass properties and
 * are added by whoever writes the equations of motion (lib/sim); so the Y'r
 * stored is the paper's Y'r, which enters equation (5) as (Y'r - m') r'.
 *
 * Regime: PMM_REGIME_ASTERN marks the paper's second X block ("after
 * propeller reversing", Table 3 at Fn 0.0319): a partial condition that holds
 * only the terms that change when the propeller turns astern. Compile it as
 * an overlay on the ahead condition of the same depth (pmm_model_compile).
 *
 * The file format is docs/model-file.md; the notation docs/terms.md.
 *
 * Ownership: a pmm_model owns every string and array inside it. Pointers it
 * hands out (pmm_model_condition, pmm_model_find_coef, notes) are borrowed:
 * valid until the model is changed or freed, and read-only. */
#ifndef PMM_MODEL_H
#define PMM_MODEL_H

#include <pmm/error.h>
#include <pmm/term.h>
#include <stddef.h>

enum pmm_regime {
	PMM_REGIME_AHEAD = 0,  /* propeller ahead: the full model */
	PMM_REGIME_ASTERN = 1  /* propeller reversed: an overlay of changed terms */
};

/* Where a value came from. */
enum pmm_source {
	PMM_SOURCE_NONE = 0,     /* not said (file: empty field) */
	PMM_SOURCE_MEASURED = 1, /* measured (mass properties, ship data) */
	PMM_SOURCE_ASSUMED = 2,  /* assumed: the note should say why */
	PMM_SOURCE_FITTED = 3,   /* a regression estimate: se and t may be set */
	PMM_SOURCE_GIVEN = 4     /* taken from a published table */
};

/* The mass properties of a condition (prime system). */
enum pmm_mass_index {
	PMM_MASS_M = 0,  /* m'  = m / (rho/2 L^3)   (file name `m`)  */
	PMM_MASS_IZ = 1, /* I'z = Iz / (rho/2 L^5)  (file name `Iz`) */
	PMM_MASS_XG = 2, /* x'G = xG / L, positive forward (file name `xG`) */
	PMM_MASS_COUNT = 3
};

/* Ship data of the whole model (all optional). */
enum pmm_ship_index {
	PMM_SHIP_LPP = 0,   /* length between perpendiculars of the model, m */
	PMM_SHIP_SCALE = 1, /* scale factor lambda (full-scale L / model L) */
	PMM_SHIP_RHO = 2,   /* water density of the tests, kg/m^3 */
	PMM_SHIP_COUNT = 3
};

/* The tested range of a condition: per state variable, the smallest and
 * largest value in the data that fitted it (docs/model-file.md, `range`
 * rows). eta is the propulsion ratio, v', r' and u' = (u - U0)/U0 are prime
 * (u' only where surge runs exist), delta and beta (drift angle,
 * atan2(-v, u)) in radians. */
enum pmm_range_index {
	PMM_RANGE_ETA = 0,
	PMM_RANGE_V = 1,
	PMM_RANGE_R = 2,
	PMM_RANGE_DELTA = 3,
	PMM_RANGE_BETA = 4,
	PMM_RANGE_U = 5,
	PMM_RANGE_COUNT = 6
};

/* lo, hi: NaN when not recorded; line: the file line of the later bound. */
typedef struct pmm_range {
	double lo, hi;
	long line;
} pmm_range;

/* A value with its provenance. value is NaN when not set; note is owned by
 * the model (NULL when none); line is the file line it was read from (0 when
 * set through the API). */
typedef struct pmm_quantity {
	double value;
	int source;
	char *note;
	long line;
} pmm_quantity;

/* One coefficient: the term, its value, and (for fitted values) the standard
 * error and t ratio, NaN when absent. note: free text (NULL for none); in a
 * model it is owned by the model, when passed to pmm_model_set_coef it is
 * copied. */
typedef struct pmm_coef {
	pmm_term term;
	double value;
	double se;
	double t;
	int source;
	const char *note;
	long line;
} pmm_coef;

/* One condition. Read-only for callers: change it through pmm_model_set_*
 * (they keep the internal bookkeeping). speed is U0 in m/s at model scale
 * (NaN if unknown); its note is the condition's free-text note and its line
 * the line of the condition row. coef[eq][0..ncoef[eq]) keep insertion
 * (file) order. */
typedef struct pmm_condition {
	double h_T;
	double Fn;
	int regime;
	pmm_quantity speed;
	pmm_quantity mass[PMM_MASS_COUNT];
	pmm_range range[PMM_RANGE_COUNT]; /* the tested range (NaN: not recorded) */
	size_t ncoef[PMM_EQ_COUNT];
	pmm_coef *coef[PMM_EQ_COUNT];
	size_t cap_[PMM_EQ_COUNT]; /* internal: allocated lengths */
} pmm_condition;

typedef struct pmm_model pmm_model;

/* A new empty model (no conditions, no ship data); NULL if out of memory.
 * The caller owns it and frees it with pmm_model_free (NULL is a no-op). */
pmm_model *pmm_model_new(void);
void pmm_model_free(pmm_model *m);

/* Ship data; value must be finite and > 0. note may be NULL (copied). */
int pmm_model_set_ship(pmm_model *m, int which, double value, int source,
		       const char *note, long line);
/* Borrowed; value NaN when not set. NULL for a bad index. */
const pmm_quantity *pmm_model_ship(const pmm_model *m, int which);

/* Adds a condition with no coefficients and no mass properties; *index (if
 * not NULL) receives its index. h_T > 0 and Fn >= 0 finite. Returns PMM_OK,
 * PMM_EDATA if a condition with the same key exists (*index then names it),
 * PMM_EINVAL, PMM_ENOMEM. */
int pmm_model_add_condition(pmm_model *m, double h_T, double Fn, int regime,
			    size_t *index);

size_t pmm_model_condition_count(const pmm_model *m);
/* A new model holding condition cond of m (and the astern overlay of the
 * same h/T, if m has one) with m's ship data, speed, mass properties,
 * tested range and coefficients (without their notes): condition 0 of *out,
 * freed with pmm_model_free. PMM_EINVAL for a bad cond, PMM_ENOMEM. */
int pmm_model_copy_condition(const pmm_model *m, size_t cond, pmm_model **out);
/* Borrowed, read-only; NULL when i is out of range. */
const pmm_condition *pmm_model_condition(const pmm_model *m, size_t i);

/* Finds the condition of the given regime whose (h/T, Fn) is within tol of
 * the key in both (tol = 0: exact); the nearest (in max-norm) if several.
 * Returns PMM_OK with *index, or PMM_ENOTFOUND. */
int pmm_model_find(const pmm_model *m, double h_T, double Fn, int regime,
		   double tol, size_t *index);

/* Approach speed U0 (m/s, model scale; NaN = unknown, else finite > 0) and
 * the condition's note (NULL for none; no line breaks). */
int pmm_model_set_speed(pmm_model *m, size_t cond, double U0, int source,
			const char *note, long line);

/* A mass property (which: enum pmm_mass_index); value finite. */
int pmm_model_set_mass(pmm_model *m, size_t cond, int which, double value,
		       int source, const char *note, long line);

/* The tested range of quantity which (enum pmm_range_index) in condition
 * cond: lo <= hi, finite. Either may be NaN to leave that bound as it is
 * (a reader meets them one row at a time); a set bound is replaced.
 * Returns PMM_OK, PMM_EINVAL (bad index, infinite bound, lo > hi). */
int pmm_model_set_range(pmm_model *m, size_t cond, int which, double lo,
			double hi, long line);

/* The file and report name of quantity which: "eta", "v", "r", "delta",
 * "beta", "u" (NULL for a bad index). */
const char *pmm_model_range_name(int which);

/* 1 if condition c records a complete tested range for at least one
 * quantity (both bounds), else 0. */
int pmm_model_has_range(const pmm_condition *c);

/* Sets the coefficient c->term of equation eq (copied): replaces the value
 * of an existing coefficient on the same term in place, otherwise appends.
 * value must be finite, se and t finite or NaN. Terms breaking the parity
 * rule are accepted (pmm_model_check reports them). */
int pmm_model_set_coef(pmm_model *m, size_t cond, int eq, const pmm_coef *c);

/* Convenience: a coefficient from a term string, no statistics. */
int pmm_model_set(pmm_model *m, size_t cond, int eq, const char *term,
		  double value, int source);

/* Removes a coefficient, keeping the order of the others. PMM_ENOTFOUND if
 * it is not there. */
int pmm_model_remove_coef(pmm_model *m, size_t cond, int eq,
			  const pmm_term *t);

/* Borrowed pointer to the coefficient on t, or NULL. */
const pmm_coef *pmm_model_find_coef(const pmm_model *m, size_t cond, int eq,
				    const pmm_term *t);

/* Convenience: *value of the coefficient on the term string term. Returns
 * PMM_OK, PMM_ENOTFOUND (no such coefficient: *value is then 0), PMM_EPARSE
 * (bad term string), PMM_EINVAL. */
int pmm_model_get(const pmm_model *m, size_t cond, int eq, const char *term,
		  double *value);

/* ---- checks ---- */

enum pmm_issue_kind {
	PMM_ISSUE_PARITY = 1,   /* term not admissible in its equation */
	PMM_ISSUE_ACCEL = 2,    /* term not linear in the accelerations */
	PMM_ISSUE_TRATIO = 3,   /* t differs from value / se */
	PMM_ISSUE_MASS = 4,     /* a mass property is missing */
	PMM_ISSUE_OVERLAY = 5   /* an astern condition without its ahead one */
};

typedef struct pmm_model_issue {
	int kind;
	size_t condition;
	int equation;     /* PMM_EQ_NONE for condition-level issues */
	pmm_term term;
	long line;        /* where it was read, 0 if not from a file */
	char text[200];
} pmm_model_issue;

/* Checks the model: every coefficient against the parity rule, added-mass
 * terms for linearity in the accelerations, t ratios against value / se,
 * mass properties present, astern conditions having an ahead condition of
 * the same h/T. Writes the first cap issues to out (out may be NULL when
 * cap is 0) and the total number to *count. Returns PMM_OK (issues are
 * warnings, not failures) or PMM_EINVAL. */
int pmm_model_check(const pmm_model *m, pmm_model_issue *out, size_t cap,
		    size_t *count);

/* ---- file ---- */

/* Reads a model file (docs/model-file.md). On success *out is a new model
 * owned by the caller. On failure *out is NULL and err (may be NULL) holds
 * code, file, line and column (the CSV field, 1-based) and a text saying
 * what was expected. Codes: PMM_EIO (cannot open/read), PMM_EPARSE (syntax:
 * bad header, ragged row, text in a number field, unknown term/record/name/
 * regime/source), PMM_EDATA (NaN or infinite numbers, a duplicate term, a
 * condition or ship item given twice, a row for an undeclared condition,
 * missing mass properties), PMM_ENOMEM. Parity breaches are not errors:
 * call pmm_model_check for them. */
int pmm_model_read(const char *path, pmm_model **out, pmm_error *err);

/* Writes m to path, every number in the shortest form that reads back to
 * the same double (at most %.17g), so that write then read is bit-identical.
 * Returns PMM_OK, PMM_EIO (err filled), PMM_EINVAL. */
int pmm_model_write(const pmm_model *m, const char *path, pmm_error *err);

/* ---- evaluation ---- */

/* A compiled condition: flat arrays, no strings, no parsing. Immutable, so
 * one compiled model may be evaluated from several threads at once. */
typedef struct pmm_model_compiled pmm_model_compiled;

#define PMM_MODEL_NO_OVERLAY ((size_t)-1)

/* Compiles condition base of m. If overlay is not PMM_MODEL_NO_OVERLAY, the
 * coefficients of that condition (typically the astern block) replace the
 * base's coefficients on the same terms, and its other terms are added; the
 * mass properties stay those of base. *out is owned by the caller (free with
 * pmm_model_compiled_free). Returns PMM_OK, PMM_EINVAL (bad index),
 * PMM_ERANGE (more than 1024 distinct monomials or 256 acceleration
 * terms), PMM_ENOMEM. */
int pmm_model_compile(const pmm_model *m, size_t base, size_t overlay,
		      pmm_model_compiled **out);
void pmm_model_compiled_free(pmm_model_compiled *c);

/* The hydrodynamic forces f[PMM_EQ_X], f[PMM_EQ_Y], f[PMM_EQ_N] (X', Y', N')
 * of all terms of the compiled condition at state s, the acceleration terms
 * included (they use s->ud, s->vd, s->rd). No rigid-body terms. */
void pmm_model_eval(const pmm_model_compiled *c, const pmm_state *s,
		    double f[PMM_EQ_COUNT]);

/* For equations of motion: f = the forces at s with the accelerations set to
 * zero, and a[i][j] = d f_i / d acc_j (acc = u., v., r.), the hydrodynamic
 * added-mass matrix, so that the forces are f + a acc. With the paper's
 * model a = [[X'u., 0, 0], [0, Y'v., Y'r.], [0, N'v., N'r.]]. Returns PMM_OK,
 * or PMM_EDATA (f and a still filled, ignoring them) when a term is not
 * linear in the accelerations. */
int pmm_model_eval_split(const pmm_model_compiled *c, const pmm_state *s,
			 double f[PMM_EQ_COUNT],
			 double a[PMM_EQ_COUNT][PMM_EQ_COUNT]);

/* The compiled condition's mass properties (m', I'z, x'G). */
void pmm_model_compiled_mass(const pmm_model_compiled *c,
			     double mass[PMM_MASS_COUNT]);

#endif
