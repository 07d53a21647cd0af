/* pmm/replay.h: free-running records (free-running model tests, sea trials)
 * and their replay: the model sails the recorded rudder angle and propeller
 * rate from the recorded initial state, and the predicted histories are set
 * beside the measured ones with error measures (docs/replay.md).
 *
 * A record is CSV (read by the project's series reader) whose comment lines
 * carry the metadata: "# scale = full|model", "# h/T = 11.9" (the model
 * condition to sail; optional) and the channel map, one line per channel,
 * "# channel KEY = COLUMN [UNIT] [FACTOR]" as in a campaign's [channels].
 * Channels: time (s), rudder (rad, the model's sign: + trailing edge to
 * port), propeller (rps) or rate (n/n0), and any of u, v (m/s, ship axes),
 * r (rad/s), psi (rad, heading, + to starboard), x, y (m, earth axes).
 * Unmapped channels are looked for under their default names in SI units.
 *
 * Ownership: pmm_replay_record_read gives a record the caller frees with
 * pmm_replay_record_free; pmm_replay_run fills a pmm_replay the caller frees with
 * pmm_replay_free (both NULL-safe). */
#ifndef PMM_REPLAY_H
#define PMM_REPLAY_H

#include <pmm/error.h>
#include <pmm/sim.h>
#include <stddef.h>

enum pmm_record_channel {
	PMM_REC_TIME = 0,
	PMM_REC_RUDDER,
	PMM_REC_PROPELLER, /* rps */
	PMM_REC_RATE,      /* n/n0 */
	PMM_REC_U,
	PMM_REC_V,
	PMM_REC_R,
	PMM_REC_PSI,
	PMM_REC_X,
	PMM_REC_Y,
	PMM_REC_COUNT
};

/* A record in SI units at its own scale. ch[k] is NULL for a channel the
 * file does not hold (time and rudder are always there). */
typedef struct pmm_record {
	size_t n;
	double *ch[PMM_REC_COUNT];
	int full_scale;  /* 1 full scale (default), 0 model scale */
	double h_T;      /* NaN when the file does not say */
	char path[256];
} pmm_record;

/* The key of a channel in "# channel KEY = ..." lines ("time", "rudder",
 * "propeller", "rate", "u", "v", "r", "psi", "x", "y"; NULL out of range). */
const char *pmm_replay_record_channel_key(int ch);

/* Reads path. Errors (err: file, line, column, what was expected): PMM_EIO,
 * PMM_EPARSE (a bad metadata line, unit or number), PMM_ENOTFOUND (time or
 * rudder missing, a mapped column missing), PMM_EDATA (fewer than 2 rows,
 * time not increasing, no u to start from, both or neither propeller and
 * rate ... see docs/replay.md), PMM_ENOMEM. */
int pmm_replay_record_read(const char *path, pmm_record **out, pmm_error *err);
void pmm_replay_record_free(pmm_record *r);

/* Error measures of one quantity between two histories: RMS and largest
 * absolute difference (predicted - measured), and the mean (bias); NaN when
 * the record lacks the channel. Units: deg, deg/s, m/s, m. */
typedef struct pmm_replay_error {
	double rms, max, mean;
} pmm_replay_error;

enum pmm_replay_quantity {
	PMM_RQ_HEADING = 0, /* deg */
	PMM_RQ_YAW_RATE,    /* deg/s */
	PMM_RQ_SPEED,       /* U, m/s */
	PMM_RQ_DRIFT,       /* beta = atan2(-v, u), deg */
	PMM_RQ_POSITION,    /* distance between the tracks, m */
	PMM_RQ_COUNT
};

/* A stretch between two rudder orders (a rudder order is the start of a
 * rudder movement: docs/replay.md), with its own errors. */
typedef struct pmm_replay_segment {
	size_t i0, i1; /* samples [i0, i1) */
	double t0, t1;
	pmm_replay_error err[PMM_RQ_COUNT];
} pmm_replay_segment;

#define PMM_REPLAY_MAX_SEGMENTS 64

/* The replay. pred: the predicted state at every record time (samples of
 * pmm/sim.h at the record's scale). err: over the whole record; the
 * position error also at the end (pos_end). sim: the run's status, message,
 * tested-range warnings (result.range_warn) and integration counts.
 * measured/predicted: the standard measures found in both histories
 * (turn: advance, transfer, tactical diameter; zig-zag: overshoots ...),
 * names as pmm_sim_result's, when the record starts from a straight
 * approach. */
typedef struct pmm_replay {
	size_t n;
	pmm_sim_sample *pred;
	pmm_replay_error err[PMM_RQ_COUNT];
	double pos_end;
	size_t nseg;
	pmm_replay_segment seg[PMM_REPLAY_MAX_SEGMENTS];
	pmm_sim_result sim;
	size_t nmeasure;
	pmm_sim_measure measured[PMM_SIM_MAX_MEASURES], predicted[PMM_SIM_MAX_MEASURES];
	char kind[32]; /* "turn", "zigzag starboard first", "zigzag port first" or
			* "" (no standard manoeuvre found); the side from the
			* predicted heading at the first reversal */
} pmm_replay;

/* Sails rec with ship s: the recorded rudder angle and propeller rate,
 * linear between samples (the rudder as recorded, no servo), from the
 * recorded initial u, v, r, heading and position (v, r, heading and
 * position 0 when absent). cfg gives the tolerance and the divergence
 * limits (cfg->full_scale is ignored: the record's scale is used).
 * Propeller: a `rate` channel is n/n0 itself; a `propeller` channel (rps)
 * is scaled so that the first sample is the approach at its own speed:
 * n/n0 = (n / n(0)) (u(0) / U0). Returns PMM_OK, PMM_EDIVERGE / PMM_EFAILED
 * (out->sim.message; the samples up to there are kept, out->n says how
 * many), PMM_EINVAL, PMM_ENOMEM. out must be zeroed or freed before. */
int pmm_replay_run(const pmm_sim_ship *s, const pmm_sim_config *cfg,
		   const pmm_record *rec, pmm_replay *out);
void pmm_replay_free(pmm_replay *r);

#endif
