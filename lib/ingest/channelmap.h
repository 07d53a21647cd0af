/* Private: how the channels of a campaign resolve against one log's header:
 * the [channels] map first, then the default names; exact names first, then
 * the name part of a field with a unit ("Fy [N]", "Fy (N)", "Fy/N"), then a
 * match ignoring case (with a note). Shared by the analysis and pmm check. */
#ifndef PMM_CHANNELMAP_H
#define PMM_CHANNELMAP_H

#include <pmm/campaign.h>
#include <pmm/series.h>

#pragma GCC visibility push(hidden)

typedef struct pmm_channel_use {
	int field;                  /* 0-based field of the log, -1: absent */
	char column[PMM_NAME_MAX];  /* the header field as written ("#N" without a header) */
	char unit[32];              /* the unit applied */
	const char *unit_from;      /* "map", "header", "units row" or "SI (default)" */
	double factor;              /* raw * factor = SI */
	int mapped;                 /* from [channels] (else a default name) */
	int ignored_case;           /* found only when case is ignored */
	int derived;                /* a sum of gauges (the gauges are in set->gauge) */
	int problem;                /* 0, or the error code of this channel */
	char why[PMM_ERROR_TEXT_MAX]; /* the message of the problem */
} pmm_channel_use;

typedef struct pmm_channel_set {
	pmm_channel_use ch[PMM_CH_COUNT];
	pmm_channel_use gauge[PMM_GAUGE_MAX]; /* the [gauges] a derived channel uses */
	char note[512];             /* "channel 'time' matched 'TIME' ignoring case; ..." */
	int nproblem;
} pmm_channel_set;

/* Resolves every channel of c for run r against header h, and checks that
 * the channels mode r->mode needs are there. Every problem is kept in its
 * channel (set->ch[id].why); the first one is also returned (its code) with
 * err filled: PMM_ENOTFOUND (a mapped column or a needed channel absent),
 * PMM_EDATA (a header unit that contradicts the map or is unknown). */
int pmm_channels_resolve(const pmm_campaign *c, const pmm_run *r, const pmm_series_header_info *h,
			 pmm_channel_set *set, pmm_error *err);

#pragma GCC visibility pop

#endif
