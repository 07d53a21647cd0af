/* pmm/structure.h: the equation structure of the paper's eq. (5), and which
 * of its terms each test mode can identify.
 *
 * Eq. (5), hydrodynamic terms only (the rigid-body terms m' u., m' v'r',
 * m' r', I'z r. come from the mass properties; docs/design-matrices.md):
 *   X: u.  0  n  nn  vv  rr  dd  vr  vvn  ddn
 *   Y: v.  r.  0  n  v  r  d  vn  dn  v|v|  r|r|  d|d|  ddd  vvr  vrr
 *   N: v.  r.  0  n  v  r  d  vn  dn  v|v|  r|r|  d|d|  ddd  vvr  vrr
 * The terms a mode identifies (the default candidates of `pmm fit`):
 *   A static drift (and eta):  X: 0 n nn vv vvn        Y, N: 0 n v vn v|v|
 *   B static rudder (and eta): X: 0 n nn dd ddn        Y, N: 0 n d dn d|d| ddd
 *   C pure sway:               X: vv                   Y, N: v v. v|v|
 *   D yaw (with drift):        X: rr vr                Y, N: r r. r|r| vrr vvr
 *   E combined sway and yaw:   X: vv rr vr             Y, N: v r v. r. v|v| r|r| vrr vvr
 *   F surge:                   X: u.                   Y, N: (none)
 */
#ifndef PMM_STRUCTURE_H
#define PMM_STRUCTURE_H

#include <pmm/term.h>
#include <stddef.h>

/* The terms of equation eq in eq. (5) (mode 0), or those mode (a letter of pmm/mode.h's table)
 * identifies; up to max terms into out, the count in *n. Returns PMM_OK,
 * PMM_EINVAL (bad equation or mode) or PMM_ERANGE (max too small). */
int pmm_structure_terms(int eq, int mode, pmm_term *out, size_t max, size_t *n);

/* Appends to out[0..*n) (at most max) the terms of equation eq that the
 * modes in the string modes identify (pmm/mode.h's table) and out does not
 * hold yet, in table order. The campaign fit extends eq. (5) so: modes A-F
 * identify nothing beyond it, G and H their cross terms. Returns PMM_OK,
 * PMM_EINVAL or PMM_ERANGE. */
int pmm_structure_add_modes(int eq, const char *modes, pmm_term *out, size_t max, size_t *n);

/* Whether t belongs to an astern block: a term in eta alone (the constant,
 * eta, eta^2, |eta| ...), what changes when the propeller turns astern and
 * what straight runs with the propeller reversed identify (Table 3's second
 * X block: X'0, X'eta, X'eta eta). */
int pmm_structure_astern_term(const pmm_term *t);

/* The same as a space-separated string of canonical terms. */
const char *pmm_structure_text(int eq, int mode);

/* Parses a space- or comma-separated term list ("v vn v|v|"). Returns PMM_OK
 * or the parse error of the first bad term, with err's column pointing into
 * the whole list. */
int pmm_structure_parse_terms(const char *list, pmm_term *out, size_t max, size_t *n, pmm_error *err);

#endif
