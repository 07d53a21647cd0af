/* pmm fit's report of repeat runs: the repeated test points with their
 * scatter, and which precision estimate each fit used (pmm/pureerror.h). */
#ifndef PMM_TOOLS_FIT_REPEATS_H
#define PMM_TOOLS_FIT_REPEATS_H

#include <pmm/campaignfit.h>
#include <pmm/pureerror.h>
#include <pmm/report.h>

#include <stdio.h>

/* The repeated points among res[0..n) (labels of pmm_repeat_labels), one
 * line per point and response component: its mode and state, its runs, the
 * mean and sd of X', Y', N' (x 1e5) and its pure-error dof; with the
 * campaign c (whose run i res[i] is; may be NULL) the runs list's repeat
 * mark of a marked point. Markdown with md. Writes nothing when there are
 * none. Returns PMM_OK or PMM_ENOMEM. */
int pmm_fit_print_repeats(FILE *f, const pmm_campaign *c, const pmm_run_result *res, size_t n,
			  const size_t *label, int md, const char *title);

/* One line on the precision estimate of a fit: the pure error against the
 * residual mean square and which one the statistics use. what names the
 * fit ("equation Y, static stage"). Nothing when pe has no repeats. */
void pmm_fit_print_precision(FILE *f, const char *what, const pmm_pure_error *pe, int md);

/* For each condition of the campaign fit f of c: its repeated points
 * (pmm_fit_print_repeats) and, per equation and stage, the precision line.
 * Nothing for a campaign without repeats. PMM_OK or PMM_ENOMEM. */
int pmm_fit_print_campaign_repeats(FILE *out, const pmm_campaign *c, const pmm_campaign_fit *f, int md);

#endif
