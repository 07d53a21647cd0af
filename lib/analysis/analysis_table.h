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

/* The model's inertia in the forces of a steady turn (a rotating-arm run,
 * motion m with its yaw_rate_const): when campaign c removes the inertia,
 * the centripetal part of the rigid-body forces at the steady state,
 * pmm_kinematics_rigid_body as for yaw runs, in fr (N, N, N m), to be added
 * to the measured forces; else zeros. One rule for a log (lib/analysis.c)
 * and a table row. */
void pmm_steady_turn_inertia(const pmm_campaign *c, const pmm_motion *m, double fr[3]);

/* The inertia flags of an analysed run (inertia_removed, inertia_included),
 * the one place they are set, for a log (lib/analysis.c) and a table row: a
 * run with accelerations (a harmonic run, or a steady turn's centripetal
 * forces) has its inertia removed when campaign c removes it, else still
 * included when c's forces include it; a steady straight-line run has none. */
void pmm_run_inertia_flags(const pmm_campaign *c, int accelerated, pmm_run_result *res);

#pragma GCC visibility pop

#endif
