/* pmm/mode.h: the test modes of the paper's Fig. 2, as one descriptor table.
 *
 * Everything the library knows about a test mode is a row of this table:
 * its letter and name, whether it is steady or harmonic, the motion the
 * mechanism imposes (and so the motion channels a log must carry), its kind
 * of design rows, the terms it identifies (eq. (5); the default candidates of
 * `pmm fit`, docs/design-matrices.md) and the `pmm plot fit` family that draws
 * it. Code asks the table (pmm_mode_find, pmm_mode_index) instead of naming
 * letters: adding a mode is one row here and its row builder in design.c. */
#ifndef PMM_MODE_H_INCLUDED
#define PMM_MODE_H_INCLUDED

#include <stddef.h>

/* The test modes' letters. */
typedef enum pmm_mode {
	PMM_MODE_A = 'A', /* static drift angle (and speed) */
	PMM_MODE_B = 'B', /* static rudder angle (and speed) */
	PMM_MODE_C = 'C', /* pure sway */
	PMM_MODE_D = 'D', /* yaw, with the heading tangent to the path, optionally with drift */
	PMM_MODE_E = 'E', /* combined sway and yaw */
	PMM_MODE_F = 'F', /* surge */
	PMM_MODE_G = 'G', /* static drift and rudder combined */
	PMM_MODE_H = 'H' /* rotating arm (circular motion test): a constant yaw rate, with drift and rudder */
} pmm_mode;

/* The number of rows of the table; arrays per mode are sized by it and
 * indexed by pmm_mode_index. */
#define PMM_MODE_COUNT 8

/* The motion the mechanism imposes on a run of the mode (bits). A sway or
 * surge oscillation needs its motion channel (sway or sway_velocity; speed),
 * a yaw oscillation the yaw or yaw_rate channel, and the phase reference of
 * the harmonic analysis is the yaw motion when there is one, else the sway,
 * else the surge. */
enum {
	PMM_MOTION_SWAY = 1u << 0,  /* an oscillation of the sway position */
	PMM_MOTION_YAW = 1u << 1,   /* an oscillation of the heading */
	PMM_MOTION_SURGE = 1u << 2, /* an oscillation of the carriage speed */
};

/* What a steady mode varies from run to run (its abscissa in plots). */
typedef enum pmm_mode_varied {
	PMM_VARIED_NONE = 0,  /* harmonic modes: the motion amplitude */
	PMM_VARIED_DRIFT,     /* static drift angle beta */
	PMM_VARIED_RUDDER,    /* static rudder angle delta */
	PMM_VARIED_DRIFT_RUDDER, /* both beta and delta, at once (mode G) */
	PMM_VARIED_YAW_RATE   /* a constant yaw rate r, with beta and delta (mode H) */
} pmm_mode_varied;

/* The kind of design rows a run of the mode gives (docs/design-matrices.md). */
typedef enum pmm_mode_rows {
	PMM_MODE_ROWS_STEADY = 0,  /* one row at the mean state against the mean force */
	PMM_MODE_ROWS_CYCLE  /* the mean and harmonic components over the cycle */
} pmm_mode_rows;

typedef struct pmm_mode_desc {
	int letter;              /* 'A'.. */
	const char *name;        /* "static drift" */
	int dynamic;             /* harmonic (oscillatory) rather than steady */
	unsigned motion;         /* PMM_MOTION_* bits imposed by the mechanism */
	pmm_mode_varied varied;  /* what a steady mode varies */
	pmm_mode_rows rows;      /* its kind of design rows */
	const char *terms_x;     /* the terms it identifies in X (space-separated) */
	const char *terms_yn;    /* ... in Y and N ("" when none) */
	const char *plot_kind;   /* the `pmm plot fit` family, NULL when none */
} pmm_mode_desc;

/* The row of mode letter (upper case), NULL for an unknown letter. */
const pmm_mode_desc *pmm_mode_find(int mode);
/* Row i of the table (0 <= i < PMM_MODE_COUNT), NULL beyond. */
const pmm_mode_desc *pmm_mode_at(size_t i);
/* The index of mode letter in the table (0..PMM_MODE_COUNT-1), -1 for an
 * unknown letter. */
int pmm_mode_index(int mode);
/* "static drift", "pure sway", ...; NULL for an unknown mode letter. */
const char *pmm_mode_name(int mode);
/* Non-zero for the oscillatory modes (C-F); G and H are steady. */
int pmm_mode_is_dynamic(int mode);
/* The PMM_MOTION_* bits of mode, 0 for a steady or unknown mode. */
unsigned pmm_mode_motion(int mode);

#endif
