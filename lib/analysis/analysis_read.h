/* The run analysis on channels already read (lib/analysis.c), for the dry
 * run of `pmm check` (lib/check.c). Private to libpmm. */
#ifndef PMM_ANALYSIS_READ_H
#define PMM_ANALYSIS_READ_H

#include <pmm/analysis.h>

#include "runread.h"

#pragma GCC visibility push(hidden)

/* The analysis of run r on its channels s, read by pmm_run_read_channels
 * (pmm_analysis_run without the reading; s is changed: the inertia is added
 * to the forces of a dynamic run). For the dry run's verdict. */
int pmm_run_analyse_read(const pmm_campaign *c, const pmm_run *r, pmm_series *s,
			 const struct columns *cols, pmm_run_result *res, pmm_error *err);

#pragma GCC visibility pop

#endif
