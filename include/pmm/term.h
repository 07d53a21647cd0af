/* pmm/term.h: the term algebra shared by fitting, PMM-test synthesis and
 * manoeuvre simulation.
 *
 * A term is a monomial in the prime-system state: a product of factors from
 * u v r d n (surge perturbation, sway velocity, yaw rate, rudder angle delta,
 * propulsion ratio eta), their absolute values |u| |v| |r| |d| |n| and the
 * accelerations u. v. r. A compiled term (pmm_term) is a plain struct holding
 * one exponent per factor, so terms can be copied, compared and stored in
 * arrays freely. Terms are written as strings such as `v|v|`, `vrr`, `ddn`,
 * `v.` and `0` (the constant); see docs/terms.md for the grammar, the
 * canonical order, the paper's notation in text, Markdown and LaTeX, and the
 * parity rule (X even, Y and N odd in (v, r, d) jointly).
 *
 * Nothing here allocates; every function is reentrant. */
#ifndef PMM_TERM_H
#define PMM_TERM_H

#include <pmm/error.h>
#include <stddef.h>

/* The state at which terms are evaluated: prime-system (SNAME) values, angles
 * in radians.
 *   u  surge perturbation u' - 1 = (u - U0) / U0, U0 the approach (reference)
 *      speed of the condition, so u = 0 on the approach and in every PMM mode
 *      run at the carriage speed U0 (only mode F changes it);
 *   v  v' = v / U,  r  r' = r L / U,  d  rudder angle delta (rad),
 *   n  propulsion ratio eta (1 at the self-propulsion point of the approach),
 *   ud u.' = u. L / U^2,  vd v.' = v. L / U^2,  rd r.' = r. L^2 / U^2. */
typedef struct pmm_state {
	double u, v, r, d, n;
	double ud, vd, rd;
} pmm_state;

/* The factors, in canonical printing order: each plain variable is followed
 * by its absolute value, then come the accelerations. */
enum pmm_factor {
	PMM_F_U = 0,  /* u     */
	PMM_F_AU,     /* |u|   */
	PMM_F_V,      /* v     */
	PMM_F_AV,     /* |v|   */
	PMM_F_R,      /* r     */
	PMM_F_AR,     /* |r|   */
	PMM_F_D,      /* d     */
	PMM_F_AD,     /* |d|   */
	PMM_F_N,      /* n     */
	PMM_F_AN,     /* |n|   */
	PMM_F_UD,     /* u.    */
	PMM_F_VD,     /* v.    */
	PMM_F_RD,     /* r.    */
	PMM_F_COUNT
};

/* Highest total degree (sum of exponents) of a term. */
#define PMM_TERM_MAX_DEGREE 8

/* A buffer of this many bytes holds any term in any style of
 * pmm_term_format(), with its equation prefix and the terminating NUL. */
#define PMM_TERM_TEXT_MAX 160

/* A compiled term: the exponent of each factor. All zero is the constant. */
typedef struct pmm_term {
	unsigned char e[PMM_F_COUNT];
} pmm_term;

/* The three equations of motion (force and moment equations). */
enum pmm_equation {
	PMM_EQ_NONE = -1, /* no equation: formats print the bare term */
	PMM_EQ_X = 0,
	PMM_EQ_Y = 1,
	PMM_EQ_N = 2,
	PMM_EQ_COUNT = 3
};

/* "X", "Y", "N" for PMM_EQ_X.. (NULL out of range), and back: the equation
 * named by s exactly, -1 for any other text. */
const char *pmm_term_eq_name(int eq);
int pmm_term_eq_parse(const char *s);

/* Output styles of pmm_term_format(), shown for the term `dn` in Y:
 *   CANON     dn              the term string (never a prefix)
 *   TEXT      Y'delta eta     ASCII, Greek spelled out
 *   UTF8      Y'δη            UTF-8 Greek letters
 *   MARKDOWN  $Y'_{\delta\eta}$  inline math, bars as \lvert \rvert so that
 *                             the text is safe inside a Markdown table
 *   LATEX     Y'_{\delta\eta} math-mode body, without the dollars */
enum pmm_term_style {
	PMM_TERM_CANON = 0,
	PMM_TERM_TEXT,
	PMM_TERM_UTF8,
	PMM_TERM_MARKDOWN,
	PMM_TERM_LATEX
};

/* Parses s (NUL-terminated) into *t. Factors may come in any order and
 * repeat (`rvv` is `vvr`). On error returns PMM_EPARSE and fills err (if not
 * NULL) with column = the 1-based character position in s of the offending
 * character (one past the end for a truncated term), line 0, no file, and a
 * text saying what was expected; *t is then the constant. Returns PMM_EINVAL
 * if s or t is NULL. */
int pmm_term_parse(const char *s, pmm_term *t, pmm_error *err);

/* Writes the canonical string of t into buf (size bytes, NUL-terminated;
 * PMM_TERM_TEXT_MAX always suffices). Returns PMM_OK, or PMM_ERANGE when
 * buf is too small (it then holds a truncated string), PMM_EINVAL for NULLs. */
int pmm_term_string(const pmm_term *t, char *buf, size_t size);

/* Writes t in a style of enum pmm_term_style, prefixed by the coefficient
 * name of equation eq ("X'", "Y'", "N'"; nothing for PMM_EQ_NONE, and never
 * for CANON). Returns as pmm_term_string(), PMM_EINVAL for an unknown style
 * or equation. */
int pmm_term_format(const pmm_term *t, int eq, int style, char *buf,
		    size_t size);

/* The constant term (all exponents zero). */
pmm_term pmm_term_constant(void);

/* Sum of the exponents (0 for the constant). */
int pmm_term_degree(const pmm_term *t);

/* 1 if a and b are the same term, else 0. */
int pmm_term_equal(const pmm_term *a, const pmm_term *b);

/* A total order for sorting: by degree, then by exponents in factor order.
 * Returns <0, 0 or >0 like strcmp. */
int pmm_term_compare(const pmm_term *a, const pmm_term *b);

/* *out = a * b. Returns PMM_OK or PMM_ERANGE if the product's degree exceeds
 * PMM_TERM_MAX_DEGREE (then *out is left unchanged). */
int pmm_term_mul(const pmm_term *a, const pmm_term *b, pmm_term *out);

/* The parity of t under (v, r, d) -> (-v, -r, -d) (with v. and r. changing
 * sign too, and every absolute value unchanged): +1 even, -1 odd. */
int pmm_term_parity(const pmm_term *t);

/* 1 if t holds nothing but powers of n and |n| (the constant included): the
 * propeller-asymmetry terms 0, n, nn allowed in Y and N. */
int pmm_term_is_asymmetry(const pmm_term *t);

/* 1 if t may appear in equation eq under the symmetry rule: in X every even
 * term; in Y and N every odd term and the asymmetry terms. 0 otherwise (also
 * for an unknown eq). */
int pmm_term_admissible(const pmm_term *t, int eq);

/* Total exponent of the accelerations u. v. r. in t. */
int pmm_term_accel_degree(const pmm_term *t);

/* The value of t at state s (a product of powers; the constant is 1). Slow
 * but simple: for design-matrix columns. For whole models use
 * pmm_model_compile() and pmm_model_eval(). */
double pmm_term_value(const pmm_term *t, const pmm_state *s);

/* The 13 factor values of s in enum pmm_factor order (x[PMM_F_AV] = |v| ...). */
void pmm_term_state_factors(const pmm_state *s, double x[PMM_F_COUNT]);

#endif
