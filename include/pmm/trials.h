/* pmm/trials.h: full-scale trial values and how to sail them.
 *
 * A trials file (docs/simulation.md, "Trial values") is CSV with one row per
 * measured (or quoted) value: the manoeuvre and its conditions (depth h/T,
 * approach speed in knots at full scale, side, rudder angle, zig-zag psi),
 * the measure's name as pmm_sim_result names it, the trial value, the
 * prediction the source itself quotes (optional), the unit, the source and
 * a note; optionally an `uncertainty` column (the trial value's standard
 * deviation). Lines starting with '#' are comments.
 *
 * Ownership: pmm_trials_read gives a pmm_trials the caller frees with
 * pmm_trials_free (NULL is a no-op); its rows are plain data. */
#ifndef PMM_TRIALS_H
#define PMM_TRIALS_H

#include <pmm/error.h>
#include <pmm/sim.h>
#include <stddef.h>

typedef struct pmm_trial {
	int kind;            /* enum pmm_sim_kind */
	double h_T;          /* water depth / draught of the condition to use */
	double speed_kn;     /* approach speed, kn at full scale */
	int side;            /* +1 starboard, -1 port, 0 not stated (an empty
			      * field: the source does not say; sail both) */
	double rudder, psi;  /* deg; psi only for zig-zags (else NaN) */
	char measure[48];    /* a measure name of pmm_sim_result */
	double trial;        /* the trial value (NaN: none given, predict only) */
	double paper;        /* the source's own prediction (NaN: none) */
	double sd;           /* the trial value's standard deviation in its unit,
			      * from the optional column `uncertainty` (NaN:
			      * not stated); pmm identify weighs it by this */
	char unit[8];        /* deg, m, s, kn, deg/s, L (ship lengths) or - */
	char source[160];
	char note[240];
	long line;
} pmm_trial;

typedef struct pmm_trials {
	size_t n;
	pmm_trial *row;
} pmm_trials;

/* Reads path. Returns PMM_OK with *out, or PMM_EIO / PMM_EPARSE (bad
 * header, unknown manoeuvre, side or unit, a number field that is not a
 * number) / PMM_EDATA (a value out of range, no rows) / PMM_ENOMEM, with
 * err giving file, line and column (1-based field). */
int pmm_trials_read(const char *path, pmm_trials **out, pmm_error *err);
void pmm_trials_free(pmm_trials *t);

/* The manoeuvre that sails trial t with a ship of info: defaults of its
 * kind, then side, rudder, psi and speed (speed_kn over the full-scale U0).
 * A trial whose side is not stated (0) gets the default side (starboard):
 * the caller that wants both sets m->side itself. Returns PMM_OK or
 * PMM_EINVAL. */
int pmm_trials_manoeuvre(const pmm_trial *t, const pmm_sim_ship_info *info,
			pmm_sim_manoeuvre *m);

/* The prediction of t's measure in t's unit from r (m -> L when the unit
 * is L); NaN when the result lacks the measure or the units disagree. */
double pmm_trials_predicted(const pmm_trial *t, const pmm_sim_result *r);

#endif
