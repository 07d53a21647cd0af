/* The unit table: every unit a campaign may name, with its factor to SI.
 * A table rather than code, so that the accepted names and the message that
 * lists them can never disagree. */
#include <pmm/error.h>
#include <pmm/units.h>

#include "names.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define KNOT (1852.0 / 3600.0)
#define KGF 9.80665

struct unit {
	pmm_dimension q;
	const char *name;
	double factor;
};

static const struct unit units[] = {
	{PMM_Q_TIME, "s", 1.0},         {PMM_Q_TIME, "ms", 1e-3},       {PMM_Q_TIME, "min", 60.0},
	{PMM_Q_LENGTH, "m", 1.0},       {PMM_Q_LENGTH, "mm", 1e-3},     {PMM_Q_LENGTH, "cm", 1e-2},
	{PMM_Q_ANGLE, "rad", 1.0},      {PMM_Q_ANGLE, "deg", DEG},      {PMM_Q_ANGLE, "\xC2\xB0", DEG},
	{PMM_Q_SPEED, "m/s", 1.0},      {PMM_Q_SPEED, "mm/s", 1e-3},    {PMM_Q_SPEED, "cm/s", 1e-2},
	{PMM_Q_SPEED, "kn", KNOT},
	{PMM_Q_RATE, "rad/s", 1.0},     {PMM_Q_RATE, "deg/s", DEG},     {PMM_Q_RATE, "\xC2\xB0/s", DEG},
	{PMM_Q_FREQUENCY, "rad/s", 1.0}, {PMM_Q_FREQUENCY, "Hz", 2.0 * M_PI},
	{PMM_Q_REVOLUTIONS, "rps", 1.0}, {PMM_Q_REVOLUTIONS, "1/s", 1.0}, {PMM_Q_REVOLUTIONS, "Hz", 1.0},
	{PMM_Q_REVOLUTIONS, "rpm", 1.0 / 60.0},
	{PMM_Q_FORCE, "N", 1.0},        {PMM_Q_FORCE, "kN", 1e3},       {PMM_Q_FORCE, "kgf", KGF},
	{PMM_Q_MOMENT, "N*m", 1.0},     {PMM_Q_MOMENT, "Nm", 1.0},      {PMM_Q_MOMENT, "N.m", 1.0},
	{PMM_Q_MOMENT, "kN*m", 1e3},    {PMM_Q_MOMENT, "kNm", 1e3},     {PMM_Q_MOMENT, "kN.m", 1e3},
	{PMM_Q_MOMENT, "kgf*m", KGF},
	{PMM_Q_MASS, "kg", 1.0},        {PMM_Q_MASS, "t", 1e3},
	{PMM_Q_INERTIA, "kg*m^2", 1.0}, {PMM_Q_INERTIA, "kgm2", 1.0},   {PMM_Q_INERTIA, "t*m^2", 1e3},
	{PMM_Q_DENSITY, "kg/m^3", 1.0}, {PMM_Q_DENSITY, "t/m^3", 1e3},
	{PMM_Q_NONE, "-", 1.0},         {PMM_Q_NONE, "1", 1.0},         {PMM_Q_NONE, "", 1.0},
};

static const char *const si_names[PMM_Q_COUNT] = {
	"s", "m", "rad", "m/s", "rad/s", "rad/s", "rps", "N", "N*m", "kg", "kg*m^2", "kg/m^3", "-"};

static const char *const quantity_names[PMM_Q_COUNT] = {
	"time", "length", "angle", "speed", "angular rate", "angular frequency",
	"propeller rate", "force", "moment", "mass", "moment of inertia", "density",
	"dimensionless number"};

const char *pmm_units_si(pmm_dimension q)
{
	return pmm_name_at(si_names, PMM_Q_COUNT, (int)q);
}

const char *pmm_units_dimension_name(pmm_dimension q)
{
	return pmm_name_at(quantity_names, PMM_Q_COUNT, (int)q);
}

char *pmm_units_list(pmm_dimension q, char *buf, size_t size)
{
	size_t n = 0;
	if (size == 0)
		return buf;
	buf[0] = '\0';
	for (size_t i = 0; i < sizeof units / sizeof units[0] && n < size; i++) {
		if (units[i].q != q)
			continue;
		int k = snprintf(buf + n, size - n, "%s%s", n ? ", " : "",
				 units[i].name[0] ? units[i].name : "(none)");
		n += k > 0 ? (size_t)k : 0;
	}
	return buf;
}

int pmm_units_factor(pmm_dimension q, const char *unit, double *factor)
{
	if (!unit)
		unit = "";
	for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
		if (units[i].q == q && strcmp(units[i].name, unit) == 0) {
			*factor = units[i].factor;
			return PMM_OK;
		}
	return PMM_ENOTFOUND;
}
