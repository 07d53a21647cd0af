/* pmm/uncspec.h: what a campaign states about the uncertainty of its inputs,
 * the [uncertainty] section of the campaign file (docs/uncertainty.md, §4),
 * and the water density from the water temperature.
 *
 * Every input has a standard uncertainty u (ISO GUM 2.3.1: the uncertainty
 * expressed as a standard deviation), a distribution of its error (normal, or
 * rectangular of half-width sqrt(3) u) and a scope: common to all runs (a
 * bias, GUM's systematic effect) or drawn afresh for every run. */
#ifndef PMM_UNCSPEC_H
#define PMM_UNCSPEC_H

#include <pmm/error.h>
#include <stddef.h>

/* The inputs whose uncertainty a campaign can state, in report order. */
typedef enum pmm_unc_id {
	PMM_UNC_X,            /* surge-force calibration */
	PMM_UNC_Y,            /* sway-force calibration */
	PMM_UNC_N,            /* yaw-moment calibration */
	PMM_UNC_SPEED,        /* carriage speed */
	PMM_UNC_SWAY_AMP,     /* sway motion amplitude */
	PMM_UNC_YAW_AMP,      /* yaw motion amplitude */
	PMM_UNC_SURGE_AMP,    /* surge motion amplitude */
	PMM_UNC_TIMING,       /* timing between motion and force channels */
	PMM_UNC_LPP,          /* model length */
	PMM_UNC_MASS,         /* model mass */
	PMM_UNC_IZ,           /* yaw moment of inertia */
	PMM_UNC_XG,           /* centre of gravity */
	PMM_UNC_TEMPERATURE,  /* water temperature (density through the ITTC tables) */
	PMM_UNC_DRIFT,        /* set drift angle */
	PMM_UNC_RUDDER,       /* set rudder angle */
	PMM_UNC_COUNT
} pmm_unc_id;

enum pmm_unc_dist { PMM_UNC_NORMAL = 0, PMM_UNC_RECTANGULAR = 1 };

/* How u is given: in the input's own unit (SI inside), as a fraction of the
 * reading, or as a fraction of a range (full scale), which makes it
 * absolute: u = fraction * range. */
enum pmm_unc_basis { PMM_UNC_ABSOLUTE = 0, PMM_UNC_OF_READING = 1 };

typedef struct pmm_unc_input {
	int set;              /* stated in the file */
	double u;             /* standard uncertainty: SI (absolute) or a fraction (of reading) */
	int basis;            /* PMM_UNC_ABSOLUTE or PMM_UNC_OF_READING */
	int dist;             /* PMM_UNC_NORMAL or PMM_UNC_RECTANGULAR */
	int per_run;          /* 0: common to all runs (bias); 1: independent per run */
	long line;            /* where it was stated (0: not from a file) */
} pmm_unc_input;

enum pmm_water { PMM_WATER_FRESH = 0, PMM_WATER_SALT = 1 };

typedef struct pmm_unc_spec {
	int present;          /* the section was there */
	pmm_unc_input in[PMM_UNC_COUNT];
	int water;            /* PMM_WATER_FRESH (default) or PMM_WATER_SALT */
	double salinity;      /* g/kg, salt water (default 35, the ITTC table's) */
	double temperature;   /* water temperature, deg C; NAN when not given */
	int repeats;          /* 1 (default): precision from repeat runs when there are any */
	char path[1024];      /* the file it was read from */
} pmm_unc_spec;

/* The INI key of an input ("X", "speed", "sway_amplitude", ...) and its name
 * for people ("Y calibration", "carriage speed", ...). */
const char *pmm_unc_key(pmm_unc_id id);
const char *pmm_unc_name(pmm_unc_id id);

/* The unit for people of an input's absolute uncertainty (SI, angles in
 * deg, the temperature in K) and the factor from SI to it. */
const char *pmm_unc_unit(pmm_unc_id id, double *scale);

/* An empty spec: nothing stated, fresh water, 35 g/kg, no temperature. */
void pmm_unc_spec_default(pmm_unc_spec *s);

/* One key = value of an [uncertainty] section, read from path at line (for
 * the messages). Returns PMM_OK or PMM_EPARSE with err saying which key,
 * what was found and what is expected. */
int pmm_unc_spec_set(pmm_unc_spec *s, const char *key, const char *value, const char *path,
		     long line, pmm_error *err);

/* Checks what the keys cannot check alone (a temperature uncertainty needs
 * the water temperature). PMM_OK or PMM_EDATA. */
int pmm_unc_spec_check(const pmm_unc_spec *s, pmm_error *err);

/* Reads a file holding an [uncertainty] section (and nothing else) into *s,
 * over what *s already holds: a lab's standard uncertainties kept beside the
 * campaign. PMM_EIO, PMM_EPARSE, PMM_EDATA. */
int pmm_unc_spec_read(const char *path, pmm_unc_spec *s, pmm_error *err);

/* ---- water (lib/water.c) ---- */

/* Density of water at temperature t (deg C, 0..40), kg/m^3, at one
 * atmosphere: fresh water (salinity 0) or sea water of salinity s (g/kg),
 * from the UNESCO (1981) one-atmosphere equation of state that the ITTC
 * tables of fresh and sea water properties (7.5-02-01-03) tabulate.
 * *drho_dt (may be NULL) receives d rho / d t, kg/m^3/K. PMM_OK, or
 * PMM_ERANGE outside 0..40 deg C or 0..42 g/kg. */
int pmm_unc_water_density(double t, double salinity, double *rho, double *drho_dt);

#endif
