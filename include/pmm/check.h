/* pmm/check.h: a dry run of a campaign: how every channel of every run
 * resolves against its log, in which unit and with which factor, the
 * sampling of each log (rate, regularity, duration, cycles at the nominal
 * frequency), and every problem and warning, all at once, before any number
 * is computed. The library part of `pmm check` (docs/cli.md). */
#ifndef PMM_CHECK_H
#define PMM_CHECK_H

#include <pmm/campaign.h>

/* One channel of one run as it resolved. */
typedef struct pmm_check_channel {
	int field;                  /* 1-based field of the log, 0: absent */
	char column[PMM_NAME_MAX];  /* the header field ("#N" without a header) */
	char unit[32];              /* the unit applied */
	const char *unit_from;      /* "map", "header", "units row", "SI (default)" */
	double factor;              /* raw * factor = SI */
	int mapped;                 /* from [channels] (else a default name) */
	int derived;                /* not one column: a sum of [gauges] (column holds the
				     * expression) or a row of a Fourier-coefficient table */
	const char *found_by;       /* "map", "default name", "gauges", "table" */
} pmm_check_channel;

typedef struct pmm_check_run {
	const pmm_run *run;         /* borrowed from the campaign */
	int status;                 /* PMM_OK, or the code of the first problem */
	int unresolved;             /* a channel the run needs (or maps) did not resolve */
	long header_line;           /* 0: no header row */
	char delimiter;             /* ',', ';', '\t', ' ' (blanks) */
	int bom;
	pmm_check_channel ch[PMM_CH_COUNT];
	size_t nrow;                /* samples (0 when the data were not read) */
	double t_start, duration;   /* s */
	double rate;                /* 1 / median time step, Hz */
	double jitter;              /* max |dt - median| / median */
	double cycles;              /* duration * omega_nominal / 2 pi (dynamic runs) */
	char note[512];             /* the preprocessing: what was subtracted, moved */
	int analysed;               /* the analysis ran on the channels read (no problem before it) */
	unsigned flags;             /* its quality flags (PMM_FLAG_*, pmm/analysis.h) */
	char quality[512];          /* why the channel checks flagged it ("" when they did not) */
	size_t nproblem, nwarning;
	char **problem;             /* messages that stop the analysis of the run */
	char **warning;             /* messages that do not */
} pmm_check_run;

typedef struct pmm_check_report {
	size_t nrun;
	pmm_check_run *run;
	size_t nproblem, nwarning, nunresolved; /* totals over the runs */
} pmm_check_report;

/* Checks every run of c: reads each header, resolves the channels, reads the
 * resolved columns (so that a damaged row is found too) and measures the
 * sampling. Problems of a run never stop the check of the others. Returns
 * PMM_OK with *out (free with pmm_check_report_free) whatever the runs'
 * problems; PMM_ENOMEM or PMM_EINVAL otherwise. */
int pmm_check_campaign(const pmm_campaign *c, pmm_check_report **out, pmm_error *err);

void pmm_check_report_free(pmm_check_report *r);

#endif
