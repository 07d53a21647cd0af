/* The analysis of a steady run given by its means in a steady-force table
 * (lib/analysis_table.c), which the run analysis calls. Private to libpmm. */
#ifndef PMM_ANALYSIS_TABLE_H
#define PMM_ANALYSIS_TABLE_H

#include <pmm/analysis.h>

#include "runtable.h"

#pragma GCC visibility push(hidden)

/* The analysis of a table run: the result pmm_analysis_run gives for a
 * constant log of the same means (pert as in pmm_analysis_run_log, NULL:
 * none). res has been started (id, mode, h_T, lpp, rho). */
int pmm_analyse_table_run(const pmm_campaign *c, const pmm_run *r, const pmm_run_perturbation *pert,
			  pmm_run_result *res, pmm_error *err);

#pragma GCC visibility pop

#endif
