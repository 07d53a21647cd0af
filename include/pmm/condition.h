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


/* The regime of condition (h_T, fn) among res[0..n): PMM_REGIME_ASTERN
 * when it has unflagged runs and all of them have eta < 0 (propeller
 * reversed: the astern block), else PMM_REGIME_AHEAD. One rule for pmm fit
 * and the campaign fit. */
int pmm_condition_regime(const pmm_run_result *res, size_t n, double h_T, double fn);

#endif
