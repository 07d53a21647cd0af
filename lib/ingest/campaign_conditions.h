/* The key rules of a test condition, shared by the campaign reader's
 * forming of conditions (lib/campaign_conditions.c) and the rules on
 * analysed runs (lib/condition.c). Private to libpmm. */
#ifndef PMM_CAMPAIGN_CONDITIONS_H
#define PMM_CAMPAIGN_CONDITIONS_H

#include <pmm/campaign.h>

#pragma GCC visibility push(hidden)

/* h/T to 0.01, the depth of a condition's key. */
double pmm_condition_key_depth(double h_T);
/* U / sqrt(g lpp) to 1e-4, the Froude number of a condition's key. */
double pmm_condition_key_froude(double U, double lpp);
/* Two depths of one condition (within 0.005). */
int pmm_condition_same_depth(double a, double b);
/* |U/U0 - 1| <= tol. */
int pmm_condition_near_speed(double U, double U0, double tol);

#pragma GCC visibility pop

#endif
