/* Private: steady runs given by their means in a steady-force table (a
 * runs-list row or a [run ID] section with X, Y, N or X', Y', N', their
 * standard deviations and sample counts) instead of a log. The keys are read
 * by lib/campaign_table.c for the campaign reader; lib/analysis_table.c turns
 * such a run into the result a constant log of the same means would give.
 * docs/campaign-format.md, "Steady-force tables". */
#ifndef PMM_RUNTABLE_H
#define PMM_RUNTABLE_H

#include <pmm/campaign.h>

#pragma GCC visibility push(hidden)

/* Non-zero when key is one of the table's keys (X, Y, N, X', Y', N',
 * sd_X ... sd_N', samples). */
int pmm_run_table_key(const char *key);

/* Sets table key `key` of run r from value; unit is the runs-list header's
 * unit ("X [kN]") or NULL (then the value may carry one: "12.5 kN"). Returns
 * 0, -1 (bad value: msg says what was found and what was expected) or -2
 * (not a table key). */
int pmm_run_table_set(pmm_run *r, const char *key, const char *value, const char *unit, char *msg,
		      size_t msgsize);

/* Checks the unit of a runs-list header field of a table key: 0 when it is
 * one (or the key is not a table key), -1 with msg when it is not a unit of
 * that key's quantity (a force for X, Y, a moment for N, none for X'). */
int pmm_run_table_header(const char *key, const char *unit, char *msg, size_t msgsize);

/* Completes run r's table once the run is read (an sd without a unit takes
 * its force's) and checks it against the run: a mode that is steady, no log
 * beside the forces, all three forces. Errors name the run's file, line and
 * column. */
int pmm_run_table_finish(pmm_run *r, pmm_error *err);


#pragma GCC visibility pop

#endif
