/* The [uncertainty] section of a campaign file: one key per input, whose
 * value states the standard uncertainty, its distribution and its scope:
 *
 *     Y = 0.25 % of reading, normal, bias
 *     N = 0.1 % of range 5 kN*m, rectangular
 *     speed = 1 mm/s, normal, per run
 *
 * Read here, in a file of its own, so that the campaign reader only hands
 * the section's keys over (lib/campaign.c), and a lab can keep its standard
 * uncertainties in a file beside the campaign (pmm_unc_spec_read). */
#include <pmm/uncspec.h>
#include <pmm/units.h>

#include "cfgvalue.h"

#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

struct unc_desc {
	const char *key, *name;
	pmm_dimension q;     /* quantity of an absolute value; PMM_Q_COUNT: a temperature */
	const char *unit;    /* default unit */
	int relative_ok;     /* may be given as % of reading */
};

static const struct unc_desc desc[PMM_UNC_COUNT] = {
	[PMM_UNC_X] = {"X", "X calibration", PMM_Q_FORCE, "N", 1},
	[PMM_UNC_Y] = {"Y", "Y calibration", PMM_Q_FORCE, "N", 1},
	[PMM_UNC_N] = {"N", "N calibration", PMM_Q_MOMENT, "N*m", 1},
	[PMM_UNC_SPEED] = {"speed", "carriage speed", PMM_Q_SPEED, "m/s", 1},
	[PMM_UNC_SWAY_AMP] = {"sway_amplitude", "sway amplitude", PMM_Q_LENGTH, "m", 1},
	[PMM_UNC_YAW_AMP] = {"yaw_amplitude", "yaw amplitude", PMM_Q_ANGLE, "deg", 1},
	[PMM_UNC_SURGE_AMP] = {"surge_amplitude", "surge amplitude", PMM_Q_LENGTH, "m", 1},
	[PMM_UNC_TIMING] = {"timing", "motion-force timing", PMM_Q_TIME, "s", 0},
	[PMM_UNC_LPP] = {"lpp", "Lpp", PMM_Q_LENGTH, "m", 1},
	[PMM_UNC_MASS] = {"mass", "mass", PMM_Q_MASS, "kg", 1},
	[PMM_UNC_IZ] = {"iz", "Iz", PMM_Q_INERTIA, "kg*m^2", 1},
	[PMM_UNC_XG] = {"xg", "xG", PMM_Q_LENGTH, "m", 0},
	[PMM_UNC_TEMPERATURE] = {"temperature", "water temperature", PMM_Q_COUNT, "K", 0},
	[PMM_UNC_DRIFT] = {"drift", "drift angle", PMM_Q_ANGLE, "deg", 0},
	[PMM_UNC_RUDDER] = {"rudder", "rudder angle", PMM_Q_ANGLE, "deg", 0},
};

const char *pmm_unc_key(pmm_unc_id id)
{
	return id >= 0 && id < PMM_UNC_COUNT ? desc[id].key : NULL;
}

const char *pmm_unc_name(pmm_unc_id id)
{
	return id >= 0 && id < PMM_UNC_COUNT ? desc[id].name : NULL;
}

const char *pmm_unc_unit(pmm_unc_id id, double *scale)
{
	if (id < 0 || id >= PMM_UNC_COUNT)
		return NULL;
	const struct unc_desc *d = &desc[id];
	if (d->q == PMM_Q_ANGLE) {
		*scale = 180 / M_PI;
		return "deg";
	}
	*scale = 1;
	return d->q == PMM_Q_COUNT ? "K" : pmm_units_si(d->q);
}

void pmm_unc_spec_default(pmm_unc_spec *s)
{
	memset(s, 0, sizeof *s);
	s->water = PMM_WATER_FRESH;
	s->salinity = 35;
	s->temperature = NAN;
	s->repeats = 1;
}

static const char other_keys[] = "water, salinity, water_temperature, repeats";

static int bad(pmm_error *err, const char *path, long line, const char *key, const char *fmt,
	       const char *what)
{
	char msg[300];
	snprintf(msg, sizeof msg, fmt, what);
	return pmm_error_set(err, PMM_EPARSE, path, line, 1, "[uncertainty] %s: %s", key, msg);
}

/* A temperature in deg C ("15.5", "15.5 C", "15.5 degC", "288.65 K"). */
static int temperature_value(const char *text, int difference, double *out, char *msg, size_t size)
{
	char buf[128], *tok[3];
	int n = pmm_cfg_tokens(text, tok, 2, buf, sizeof buf);
	if (n < 1 || pmm_cfg_number(tok[0], out, msg, size) != 0) {
		snprintf(msg, size, "expected a temperature (a number and C or K), found '%s'", text);
		return -1;
	}
	if (n == 2 && !strcmp(tok[1], "K")) {
		if (!difference)
			*out -= 273.15;
	} else if (n == 2 && strcmp(tok[1], "C") && strcmp(tok[1], "degC")) {
		snprintf(msg, size, "unknown temperature unit '%s' (expected C, degC or K)", tok[1]);
		return -1;
	}
	return 0;
}

/* The amount: "NUMBER [UNIT]", "NUMBER %" or "NUMBER % of reading", or
 * "NUMBER % of range NUMBER [UNIT]". */
static int amount(const struct unc_desc *d, const char *text, pmm_unc_input *in, char *msg,
		  size_t size)
{
	const char *pct = strchr(text, '%');
	if (!pct) {
		in->basis = PMM_UNC_ABSOLUTE;
		if (d->q == PMM_Q_COUNT)
			return temperature_value(text, 1, &in->u, msg, size);
		return pmm_cfg_quantity(text, d->q, d->unit, &in->u, msg, size);
	}
	char num[64];
	size_t len = (size_t)(pct - text);
	if (len >= sizeof num) {
		snprintf(msg, size, "expected a number before '%%', found '%s'", text);
		return -1;
	}
	memcpy(num, text, len);
	num[len] = '\0';
	double p;
	char *e = num + len;
	while (e > num && (e[-1] == ' ' || e[-1] == '\t'))
		*--e = '\0';
	if (pmm_cfg_number(num, &p, msg, size) != 0)
		return -1;
	const char *rest = pct + 1;
	while (*rest == ' ' || *rest == '\t')
		rest++;
	if (!*rest || !strcasecmp(rest, "of reading")) {
		if (!d->relative_ok) {
			snprintf(msg, size, "a %% of reading does not apply here: give the value in %s",
				 d->q == PMM_Q_COUNT ? "K" : pmm_units_si(d->q));
			return -1;
		}
		in->basis = PMM_UNC_OF_READING;
		in->u = p / 100;
		return 0;
	}
	if (!strncasecmp(rest, "of range", 8) && d->q != PMM_Q_COUNT) {
		double range;
		if (pmm_cfg_quantity(rest + 8, d->q, d->unit, &range, msg, size) != 0)
			return -1;
		in->basis = PMM_UNC_ABSOLUTE;
		in->u = p / 100 * fabs(range);
		return 0;
	}
	snprintf(msg, size, "after '%%' expected nothing, 'of reading' or 'of range VALUE UNIT', found '%s'",
		 rest);
	return -1;
}

static int input_value(const struct unc_desc *d, const char *value, pmm_unc_input *in, char *msg,
		       size_t size)
{
	char buf[256];
	if (strlen(value) >= sizeof buf) {
		snprintf(msg, size, "value too long");
		return -1;
	}
	snprintf(buf, sizeof buf, "%s", value);
	int nf = 0;
	for (char *save = NULL, *f = strtok_r(buf, ",", &save); f; f = strtok_r(NULL, ",", &save), nf++) {
		while (*f == ' ' || *f == '\t')
			f++;
		char *e = f + strlen(f);
		while (e > f && (e[-1] == ' ' || e[-1] == '\t'))
			*--e = '\0';
		if (nf == 0) {
			if (amount(d, f, in, msg, size) != 0)
				return -1;
		} else if (!strcasecmp(f, "normal")) {
			in->dist = PMM_UNC_NORMAL;
		} else if (!strcasecmp(f, "rectangular") || !strcasecmp(f, "uniform")) {
			in->dist = PMM_UNC_RECTANGULAR;
		} else if (!strcasecmp(f, "bias") || !strcasecmp(f, "common")) {
			in->per_run = 0;
		} else if (!strcasecmp(f, "per run") || !strcasecmp(f, "per-run") || !strcasecmp(f, "run")) {
			in->per_run = 1;
		} else {
			snprintf(msg, size, "unknown word '%s' (expected normal or rectangular, bias or per run)", f);
			return -1;
		}
	}
	if (nf == 0) {
		snprintf(msg, size, "expected a standard uncertainty, e.g. '0.2 %% of reading, normal, bias'");
		return -1;
	}
	if (!(in->u >= 0) || !isfinite(in->u)) {
		snprintf(msg, size, "a standard uncertainty must be >= 0");
		return -1;
	}
	return 0;
}

int pmm_unc_spec_set(pmm_unc_spec *s, const char *key, const char *value, const char *path,
		     long line, pmm_error *err)
{
	char msg[300];
	s->present = 1;
	for (int id = 0; id < PMM_UNC_COUNT; id++) {
		if (strcmp(key, desc[id].key))
			continue;
		pmm_unc_input in = {.set = 1, .line = line};
		if (input_value(&desc[id], value, &in, msg, sizeof msg) != 0)
			return bad(err, path, line, key, "%s", msg);
		s->in[id] = in;
		return PMM_OK;
	}
	if (!strcmp(key, "water")) {
		if (!strcasecmp(value, "fresh"))
			s->water = PMM_WATER_FRESH;
		else if (!strcasecmp(value, "salt") || !strcasecmp(value, "sea"))
			s->water = PMM_WATER_SALT;
		else
			return bad(err, path, line, key, "expected fresh or salt, found '%s'", value);
		return PMM_OK;
	}
	if (!strcmp(key, "salinity")) {
		if (pmm_cfg_number(value, &s->salinity, msg, sizeof msg) != 0 || !(s->salinity >= 0) ||
		    s->salinity > 42)
			return bad(err, path, line, key, "expected a salinity in g/kg from 0 to 42, found '%s'",
				   value);
		return PMM_OK;
	}
	if (!strcmp(key, "water_temperature")) {
		if (temperature_value(value, 0, &s->temperature, msg, sizeof msg) != 0)
			return bad(err, path, line, key, "%s", msg);
		if (!(s->temperature >= 0 && s->temperature <= 40))
			return bad(err, path, line, key,
				   "the water tables cover 0 to 40 C, found '%s'", value);
		return PMM_OK;
	}
	if (!strcmp(key, "repeats")) {
		if (pmm_cfg_flag(value, &s->repeats, msg, sizeof msg) != 0)
			return bad(err, path, line, key, "%s", msg);
		return PMM_OK;
	}
	char known[400];
	size_t n = 0;
	for (int id = 0; id < PMM_UNC_COUNT; id++)
		n += (size_t)snprintf(known + n, sizeof known - n, "%s, ", desc[id].key);
	snprintf(known + n, sizeof known - n, "%s", other_keys);
	return pmm_error_set(err, PMM_EPARSE, path, line, 1, "unknown key '%s' in [uncertainty] (known keys: %s)",
			     key, known);
}

int pmm_unc_spec_check(const pmm_unc_spec *s, pmm_error *err)
{
	const pmm_unc_input *t = &s->in[PMM_UNC_TEMPERATURE];
	if (t->set && isnan(s->temperature))
		return pmm_error_set(err, PMM_EDATA, s->path, t->line, 1,
				     "[uncertainty] temperature: an uncertainty of the water temperature "
				     "needs the temperature itself: add water_temperature = DEG C");
	return PMM_OK;
}

struct reader {
	pmm_unc_spec *s;
	const char *path;
	FILE *fp;
	long line;
	pmm_error *err;
	int status;
};

static char *line_reader(char *str, int num, void *stream)
{
	struct reader *r = stream;
	char *s = fgets(str, num, r->fp);
	if (s)
		r->line++;
	return s;
}

static int on_key(void *user, const char *section, const char *name, const char *value)
{
	struct reader *r = user;
	if (r->status != PMM_OK)
		return 0;
	if (strcmp(section, "uncertainty")) {
		r->status = pmm_error_set(r->err, PMM_EPARSE, r->path, r->line, 1,
					  "unknown section [%s] (an uncertainty file holds only [uncertainty])",
					  section);
		return 0;
	}
	r->status = pmm_unc_spec_set(r->s, name, value, r->path, r->line, r->err);
	return r->status == PMM_OK;
}

int pmm_unc_spec_read(const char *path, pmm_unc_spec *s, pmm_error *err)
{
	if (!path || !s)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "invalid arguments");
	struct reader r = {.s = s, .path = path, .err = err, .status = PMM_OK};
	r.fp = fopen(path, "r");
	if (!r.fp)
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot open the uncertainty file");
	int rc = ini_parse_stream(line_reader, &r, on_key, &r);
	fclose(r.fp);
	if (r.status == PMM_OK && rc != 0)
		r.status = pmm_error_set(err, PMM_EPARSE, path, rc, 1,
					 "expected '[uncertainty]', 'key = value' or a comment");
	if (r.status == PMM_OK) {
		snprintf(s->path, sizeof s->path, "%s", path);
		r.status = pmm_unc_spec_check(s, err);
	}
	return r.status;
}
