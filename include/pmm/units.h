/* pmm/units.h: the units a campaign file or channel map may name, and their
 * factors to SI (m, s, rad, N, N m, kg). Angles are radians inside pmm; the
 * files may say deg. Unit names are matched exactly (case-sensitive: "N" is
 * newton, "mm" millimetre). */
#ifndef PMM_UNITS_H
#define PMM_UNITS_H

#include <stddef.h>

/* The physical quantities of PMM channels and run parameters. */
typedef enum pmm_dimension {
	PMM_Q_TIME,          /* s, ms, min */
	PMM_Q_LENGTH,        /* m, mm, cm */
	PMM_Q_ANGLE,         /* rad, deg */
	PMM_Q_SPEED,         /* m/s, mm/s, cm/s, kn */
	PMM_Q_RATE,          /* angular rate: rad/s, deg/s */
	PMM_Q_FREQUENCY,     /* angular frequency: rad/s, Hz (cycles per second) */
	PMM_Q_REVOLUTIONS,   /* propeller rate: rps, 1/s, Hz, rpm */
	PMM_Q_FORCE,         /* N, kN, kgf */
	PMM_Q_MOMENT,        /* N*m, Nm, N.m, kN*m, kNm, kN.m, kgf*m */
	PMM_Q_MASS,          /* kg, t */
	PMM_Q_INERTIA,       /* kg*m^2, kgm2, t*m^2 */
	PMM_Q_DENSITY,       /* kg/m^3, t/m^3 */
	PMM_Q_NONE,          /* a plain number: "-", "1", "" */
	PMM_Q_COUNT
} pmm_dimension;

/* The SI unit name of a quantity ("m", "rad/s", ...; NULL out of range). */
const char *pmm_units_si(pmm_dimension q);

/* The quantity's name for messages ("length", "angle", ...; NULL out of range). */
const char *pmm_units_dimension_name(pmm_dimension q);

/* Looks up unit for quantity q: *factor is what a value in that unit is
 * multiplied by to give SI. Returns PMM_OK or PMM_ENOTFOUND. */
int pmm_units_factor(pmm_dimension q, const char *unit, double *factor);

/* Writes the accepted unit names of q, comma-separated, into buf (for
 * messages). Returns buf. */
char *pmm_units_list(pmm_dimension q, char *buf, size_t size);

#endif
