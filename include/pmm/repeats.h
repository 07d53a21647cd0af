/* pmm/repeats.h: repeat runs of a test point. Two runs repeat one another
 * when they share the mode and the condition and their set state (speed,
 * drift, rudder, eta, motion amplitudes and frequency) agrees within the
 * tolerances, or the runs list marks them as repeats (a `repeat` column or
 * key naming the group). Repeats give the precision (type A, ISO GUM 4.2) of what a
 * test point measures, without a model in between: the uncertainty module
 * uses them (pmm/uncertainty.h), and the steady tests can. */
#ifndef PMM_REPEATS_H
#define PMM_REPEATS_H

#include <pmm/campaign.h>

typedef struct pmm_repeat_tol {
	double h_T;         /* absolute, default 0.01 (the condition's rounding) */
	double speed;       /* relative, default 0.005 */
	double angle;       /* drift and rudder, rad, default 0.1 deg */
	double eta;         /* absolute, default 0.005 */
	double amplitude;   /* relative, default 0.01 (sway, yaw, surge) */
	double frequency;   /* relative, default 0.005; also a rotating arm's yaw rate (H) */
} pmm_repeat_tol;

void pmm_repeats_tol_default(pmm_repeat_tol *t);

/* Non-zero when runs a and b repeat one another: the same mode and depth,
 * and either the same repeat mark of the runs list (pmm_run.repeat; a
 * marked run repeats only runs with its mark) or, when neither is marked,
 * their nominal set values within the tolerances. */
int pmm_repeats_match(const pmm_run *a, const pmm_run *b, const pmm_repeat_tol *t);

/* Groups the runs of c: group[i] (c->nrun entries) is the index of the first
 * run of run i's group, i itself for the first run of a group and for a run
 * without repeats. Runs with want[i] == 0 (want may be NULL: all) stay
 * alone. Returns the number of groups with two runs or more. */
size_t pmm_repeats_find(const pmm_campaign *c, const pmm_repeat_tol *t, const unsigned char *want,
			size_t *group);

#endif
