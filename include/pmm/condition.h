/* pmm/condition.h: the test conditions (water depth h/T and reference speed
 * U0) that group a campaign's analysed runs, as the quick look, pmm fit, the
 * campaign fit, the plots and the uncertainty analysis all group them.
 *
 * The rules (docs/campaign-format.md, "Test conditions"):
 * - a run belongs to the [condition NAME] its `condition` key names, or to a
 *   named condition of its depth whose U0 its nominal speed matches within
 *   group_tolerance; the other runs are grouped by depth (to 0.01) and
 *   nominal speed (relative, within group_tolerance);
 * - a condition is keyed (h/T, Fn) by its depth to 0.01 and the Froude
 *   number of U0 to 1e-4; U0 is the named condition's `speed`, or the mean
 *   nominal speed of a group's runs;
 * - a run's measured mean speed must match its nominal within
 *   speed_tolerance (else an error naming the run and both values);
 * - with a propeller rate n0 in the condition and the run's rate n, the
 *   run's eta is (n/n0)(U0/U), U its measured mean speed: so a speed series
 *   at constant n pools into one condition (pool = yes). */
#ifndef PMM_CONDITION_H
#define PMM_CONDITION_H

#include <pmm/analysis.h>
#include <stddef.h>

#define PMM_CONDITION_SPEED_TOLERANCE 0.02
#define PMM_CONDITION_GROUP_TOLERANCE 0.01

/* Sets the default tolerances. */
void pmm_condition_opts_defaults(pmm_condition_opts *o);

/* Forms the conditions of campaign c (pmm_campaign_read calls it once the
 * runs are read): checks the named conditions (c->cond[0..c->ncond)), puts
 * every run in one (runs of a named condition take its h_T and speed when
 * they give none), appends the conditions formed from the other runs, and
 * sets each run's cond. Runs without a positive speed or h_T > 1 are left
 * for the campaign's own checks. Errors (PMM_EDATA, with file and line): an
 * unknown condition name, a run whose depth or speed contradicts its named
 * condition (speed: unless pool = yes), pool = yes without a propeller_rate,
 * two conditions with one key, a run giving both eta and propeller_rate in a
 * condition with n0. */
int pmm_conditions_form(pmm_campaign *c, pmm_error *err);

/* The condition of run r of campaign c put on its analysis res (the run
 * analysis calls it): res->cond, cond_h_t and cond_fn; res->prop_rate the
 * nominal rate when no propeller channel was logged; res->eta = (n/n0)(U0/U)
 * when the condition has n0 and the run a rate. With check_speed, the
 * measured mean speed res->U against the nominal r->speed (PMM_EDATA beyond
 * speed_tolerance, naming the run and both values). A pooled run at another
 * speed without a propeller rate is PMM_EDATA. */
int pmm_run_condition_apply(const pmm_campaign *c, const pmm_run *r, pmm_run_result *res,
			    int check_speed, pmm_error *err);

/* The key (h/T, Fn) of a run's condition (*h_T, *fn), and whether a run
 * belongs to the condition so keyed. A result that carries no condition
 * (cond_fn == 0: built by hand, or read back from a table) is keyed on its
 * own h/T to 0.01 and measured Fn to 1e-4. */
void pmm_condition_of_run(const pmm_run_result *r, double *h_T, double *fn);
int pmm_condition_has_run(const pmm_run_result *r, double h_T, double fn);

/* The condition of campaign c keyed (h_T, fn), or NULL. */
const pmm_test_condition *pmm_condition_find(const pmm_campaign *c, double h_T, double fn);

/* The condition's name for messages and titles: "NAME (h/T 1.5, Fn 0.0655)"
 * for a named condition, "h/T 1.5 Fn 0.0655" for one the reader formed (c
 * may be NULL). Returns buf. */
char *pmm_condition_label(const pmm_campaign *c, double h_T, double fn, char *buf, size_t size);

/* The regime of condition (h_T, fn) among res[0..n): PMM_REGIME_ASTERN
 * when it has unflagged runs and all of them have eta < 0 (propeller
 * reversed: the astern block), else PMM_REGIME_AHEAD. One rule for pmm fit
 * and the campaign fit. */
int pmm_condition_regime(const pmm_run_result *res, size_t n, double h_T, double fn);

#endif
