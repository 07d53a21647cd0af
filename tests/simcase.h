/* The set-up the simulator tests share: a ship made from a model's
 * condition, as a check. Static inline functions, like check.h, so each test
 * includes what it uses. */
#ifndef PMM_TEST_SIMCASE_H
#define PMM_TEST_SIMCASE_H

#include "check.h"

#include <pmm/sim.h>

/* The simulator's ship of condition cond of m; a failure is a failed check
 * (NULL). The ship keeps what it needs of m. */
static inline pmm_sim_ship *test_sim_ship(const pmm_model *m, size_t cond)
{
	pmm_sim_ship *s = NULL;
	pmm_error err = {0};
	CHECK(pmm_sim_ship_new(m, cond, &s, &err) == PMM_OK, "%s", err.text);
	return s;
}

#endif
