/* The test plan of a virtual PMM campaign: an INI file (libinih) with the
 * ship particulars, the programme's common settings, the noise model and one
 * [mode X] section per grid of runs (docs/synth.md). Read into the plain
 * struct pmm_synth_plan, which code may also fill directly.
 *
 * As in the campaign reader, every unknown section or key is an error with
 * its line: a misspelt `drfit` silently taking its default would sail a
 * whole programme at zero drift. The rules every INI reader shares (a key or
 * section given twice, bounded lines, line numbers) are inifile.c's; lists
 * may go on on indented lines, single values may not. */
#include "cfgvalue.h"
#include "inifile.h"

#include <pmm/synth.h>
#include <pmm/units.h>

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)

void pmm_synth_plan_default(pmm_synth_plan *p)
{
	memset(p, 0, sizeof *p);
	p->ship.rho = 1000.0;
	p->ship.scale = 1.0;
	p->cb = NAN;
	p->Fn = NAN;
	p->speed = NAN;
	p->rate = 10.0;
	p->static_duration = 20.0;
	p->frequency = NAN;
	p->periods = 3.0;
	p->transient_periods = 1.0;
	p->tail_periods = 0.1;
	p->include_inertia = 1;
	p->seed = 1;
	for (int i = 0; i < PMM_CH_COUNT; i++)
		p->channel[i].factor = 1.0;
}

void pmm_synth_plan_free(pmm_synth_plan *p)
{
	free(p);
}

int pmm_synth_plan_scale_noise(pmm_synth_plan *p, double factor)
{
	if (!p || !(factor >= 0) || !isfinite(factor))
		return PMM_EINVAL;
	for (int i = 0; i < PMM_CH_COUNT; i++)
		p->noise[i] *= factor;
	return PMM_OK;
}

/* ---- the reader's state ---- */

struct reader {
	pmm_synth_plan *p;
	const char *path;
	long line;
	long header_line;              /* line of the last [section] header read */
	int continued;                 /* the value continues the key of an earlier line */
	char section[PMM_NAME_MAX];
	pmm_synth_grid *grid;          /* current [mode ...] section */
	pmm_error *err;
	int status;
};

/* An error of the section itself, reported at its header. */
static int fail(struct reader *r, int code, const char *msg)
{
	if (r->status == PMM_OK) {
		pmm_error_set(r->err, code, r->path, r->header_line, 0, "%s", msg);
		r->status = code;
	}
	return 0;
}

static int bad_value(struct reader *r, const char *name, const char *msg)
{
	if (r->status == PMM_OK) {
		pmm_error_set(r->err, PMM_EPARSE, r->path, r->line, 0, "[%s] %s: %s", r->section, name,
			      msg);
		r->status = PMM_EPARSE;
	}
	return 0;
}

static int bad_key(struct reader *r, const char *name, const char *known)
{
	if (r->status == PMM_OK) {
		pmm_error_set(r->err, PMM_EPARSE, r->path, r->line, 1,
			      "unknown key '%s' in [%s] (known keys: %s)", name, r->section, known);
		r->status = PMM_EPARSE;
	}
	return 0;
}

/* Keys that take one value: an indented line may not continue them (a list
 * may go on on the next, indented line). A key given twice is inifile.c's. */
static int once(struct reader *r, const char *name, const char *const *keys, size_t nkeys)
{
	if (!r->continued)
		return 1;
	for (size_t i = 0; i < nkeys; i++)
		if (!strcmp(keys[i], name)) {
			bad_value(r, name, "takes one value: an indented line cannot continue it");
			return 0;
		}
	return 1;
}

/* ---- values ---- */

static int quantity(struct reader *r, const char *name, const char *value, pmm_dimension q,
		    const char *unit, double *out)
{
	char msg[256];
	if (pmm_cfg_quantity(value, q, unit, out, msg, sizeof msg) != 0)
		return bad_value(r, name, msg);
	return 1;
}

static int number(struct reader *r, const char *name, const char *value, double *out)
{
	char msg[256];
	if (pmm_cfg_number(value, out, msg, sizeof msg) != 0)
		return bad_value(r, name, msg);
	return 1;
}

static char *trim(char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	size_t n = strlen(s);
	while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
		s[--n] = '\0';
	return s;
}

/* Appends "A" or "A:STEP:B" (a range, both ends included) times factor. */
static int list_item(pmm_synth_list *l, const char *num, double factor, char *msg, size_t size)
{
	double v[3] = {0, 0, 0};
	int k = 0;
	char buf[128];
	snprintf(buf, sizeof buf, "%s", num);
	for (char *s = buf, *colon; s; s = colon ? colon + 1 : NULL) {
		colon = strchr(s, ':');
		if (colon)
			*colon = '\0';
		if (k == 3 || pmm_cfg_number(s, &v[k++], msg, size) != 0) {
			if (k == 3 || strchr(num, ':'))
				snprintf(msg, size, "a range is FIRST:STEP:LAST, found '%s'", num);
			return -1;
		}
	}
	if (k == 2) {
		snprintf(msg, size, "a range is FIRST:STEP:LAST, found '%s'", num);
		return -1;
	}
	size_t count = 1;
	if (k == 3) {
		double span = v[1] != 0 ? (v[2] - v[0]) / v[1] : -1;
		if (span < -1e-9 || span > 1e6) {
			snprintf(msg, size, "range '%s': the step must lead from FIRST to LAST", num);
			return -1;
		}
		count = (size_t)floor(span + 1e-9) + 1;
	}
	for (size_t i = 0; i < count; i++) {
		if (l->n == PMM_SYNTH_LIST_MAX) {
			snprintf(msg, size, "more than %d values", PMM_SYNTH_LIST_MAX);
			return -1;
		}
		double x = (v[0] + (double)i * v[1]) * factor;
		if (!isfinite(x)) {  /* finite in the file's unit, not in SI */
			snprintf(msg, size, "'%s' is out of range in SI units", num);
			return -1;
		}
		l->v[l->n++] = x;
	}
	return 0;
}

/* "v1, v2, ... [unit]": a unit after the last value applies to every value
 * without its own. Appends to l (an indented continuation line extends the list). */
static int parse_list(const char *text, pmm_dimension q, const char *def_unit, pmm_synth_list *l,
		      char *msg, size_t size)
{
	char buf[1024], *item[PMM_SYNTH_LIST_MAX + 1];
	int n = 0;
	snprintf(buf, sizeof buf, "%s", text);
	for (char *s = buf, *comma; n <= PMM_SYNTH_LIST_MAX; s = comma + 1) {
		comma = strchr(s, ',');
		if (comma)
			*comma = '\0';
		item[n++] = trim(s);
		if (!comma)
			break;
	}
	if (n > 1 && !*item[n - 1])
		n--;  /* "a, b," : the list goes on on the next (indented) line */
	char tb[256], *tok[3];
	const char *unit = def_unit;
	char last_unit[64] = "";
	if (pmm_cfg_tokens(item[n - 1], tok, 2, tb, sizeof tb) == 2) {
		snprintf(last_unit, sizeof last_unit, "%s", tok[1]);
		unit = last_unit;
	}
	for (int i = 0; i < n; i++) {
		int nt = pmm_cfg_tokens(item[i], tok, 2, tb, sizeof tb);
		if (nt < 1) {
			snprintf(msg, size, "empty value in the list '%s'", text);
			return -1;
		}
		const char *u = nt == 2 ? tok[1] : unit;
		double f;
		if (pmm_units_factor(q, u, &f) != PMM_OK) {
			char known[160];
			snprintf(msg, size, "unknown %s unit '%s' (expected one of: %s)", pmm_units_dimension_name(q),
				 u, pmm_units_list(q, known, sizeof known));
			return -1;
		}
		if (list_item(l, tok[0], f, msg, size) != 0)
			return -1;
	}
	return 0;
}

static int list(struct reader *r, const char *name, const char *value, pmm_dimension q,
		const char *unit, pmm_synth_list *l)
{
	char msg[256];
	if (parse_list(value, q, unit, l, msg, sizeof msg) != 0)
		return bad_value(r, name, msg);
	return 1;
}

/* ---- sections ---- */

static int plan_key(struct reader *r, const char *name, const char *value)
{
	static const char *const keys[] = {"name", "description", "seed", "digits", "Fn", "speed",
					   "sampling_rate", "static_duration", "frequency", "periods",
					   "transient_periods", "tail_periods",
					   "forces_include_inertia", "propeller_rate"};
	pmm_synth_plan *p = r->p;
	char msg[256];
	if (!once(r, name, keys, sizeof keys / sizeof keys[0]))
		return 0;
	if (!strcmp(name, "name"))
		snprintf(p->name, sizeof p->name, "%s", value);
	else if (!strcmp(name, "description"))
		snprintf(p->description, sizeof p->description, "%s", value);
	else if (!strcmp(name, "seed")) {
		char *end;
		unsigned long long s = strtoull(value, &end, 10);
		if (!*value || *end || value[0] == '-')
			return bad_value(r, name, "expected a whole number >= 0");
		p->seed = (uint64_t)s;
	} else if (!strcmp(name, "digits")) {
		double d;
		if (!strcmp(value, "exact"))
			p->digits = 0;
		else if (!number(r, name, value, &d))
			return 0;
		else if (d != floor(d) || d < 1 || d > 17)
			return bad_value(r, name, "expected 'exact' or a whole number from 1 to 17");
		else
			p->digits = (int)d;
	} else if (!strcmp(name, "depths")) {
		if (!strcmp(value, "all"))
			p->all_depths = 1;
		else
			return list(r, name, value, PMM_Q_NONE, "", &p->depths);
	} else if (!strcmp(name, "Fn"))
		return number(r, name, value, &p->Fn);
	else if (!strcmp(name, "speed"))
		return quantity(r, name, value, PMM_Q_SPEED, "m/s", &p->speed);
	else if (!strcmp(name, "sampling_rate"))
		return quantity(r, name, value, PMM_Q_REVOLUTIONS, "Hz", &p->rate);
	else if (!strcmp(name, "static_duration"))
		return quantity(r, name, value, PMM_Q_TIME, "s", &p->static_duration);
	else if (!strcmp(name, "frequency"))
		return quantity(r, name, value, PMM_Q_FREQUENCY, "rad/s", &p->frequency);
	else if (!strcmp(name, "periods"))
		return number(r, name, value, &p->periods);
	else if (!strcmp(name, "transient_periods"))
		return number(r, name, value, &p->transient_periods);
	else if (!strcmp(name, "tail_periods"))
		return number(r, name, value, &p->tail_periods);
	else if (!strcmp(name, "forces_include_inertia")) {
		if (pmm_cfg_flag(value, &p->include_inertia, msg, sizeof msg))
			return bad_value(r, name, msg);
	} else if (!strcmp(name, "propeller_rate"))
		return quantity(r, name, value, PMM_Q_REVOLUTIONS, "rps", &p->prop_rate);
	else
		return bad_key(r, name,
			       "name, description, seed, digits, depths, Fn, speed, sampling_rate, "
			       "static_duration, frequency, periods, transient_periods, tail_periods, "
			       "forces_include_inertia, propeller_rate");
	return 1;
}

static int ship_key(struct reader *r, const char *name, const char *value)
{
	static const char *const keys[] = {"name", "lpp", "beam", "draught", "mass", "iz",
					   "radius_of_gyration", "xg", "rho", "scale", "cb", "note"};
	pmm_ship *s = &r->p->ship;
	if (!once(r, name, keys, sizeof keys / sizeof keys[0]))
		return 0;
	/* the ship's quantities, each in its default unit */
	static const struct {
		const char *key;
		pmm_dimension q;
		const char *unit;
		size_t offset;
	} qty[] = {
		{"lpp", PMM_Q_LENGTH, "m", offsetof(pmm_ship, lpp)},
		{"beam", PMM_Q_LENGTH, "m", offsetof(pmm_ship, beam)},
		{"draught", PMM_Q_LENGTH, "m", offsetof(pmm_ship, draught)},
		{"mass", PMM_Q_MASS, "kg", offsetof(pmm_ship, mass)},
		{"iz", PMM_Q_INERTIA, "kg*m^2", offsetof(pmm_ship, iz)},
		{"radius_of_gyration", PMM_Q_LENGTH, "m", offsetof(pmm_ship, kzz)},
		{"xg", PMM_Q_LENGTH, "m", offsetof(pmm_ship, xg)},
		{"rho", PMM_Q_DENSITY, "kg/m^3", offsetof(pmm_ship, rho)},
	};
	for (size_t k = 0; k < sizeof qty / sizeof qty[0]; k++)
		if (!strcmp(name, qty[k].key))
			return quantity(r, name, value, qty[k].q, qty[k].unit,
					(double *)((char *)s + qty[k].offset));
	if (!strcmp(name, "name"))
		snprintf(s->name, sizeof s->name, "%s", value);
	else if (!strcmp(name, "note"))
		snprintf(r->p->ship_note, sizeof r->p->ship_note, "%s", value);
	else if (!strcmp(name, "scale"))
		return number(r, name, value, &s->scale);
	else if (!strcmp(name, "cb"))
		return number(r, name, value, &r->p->cb);
	else
		return bad_key(r, name, "name, lpp, beam, draught, mass, iz, radius_of_gyration, xg, "
					"rho, scale, cb, note");
	return 1;
}

/* The logged channels (sway_velocity and yaw_rate are not logged). */
static int logged_channel(const char *name)
{
	static const int ids[] = {PMM_CH_TIME, PMM_CH_SPEED, PMM_CH_SWAY, PMM_CH_YAW, PMM_CH_RUDDER,
				  PMM_CH_PROPELLER, PMM_CH_ETA, PMM_CH_X, PMM_CH_Y, PMM_CH_N};
	for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++)
		if (!strcmp(name, pmm_campaign_channel_key(ids[i])))
			return ids[i];
	return -1;
}

pmm_dimension pmm_synth_channel_dimension(int id)
{
	switch (id) {
	case PMM_CH_TIME: return PMM_Q_TIME;
	case PMM_CH_SPEED: return PMM_Q_SPEED;
	case PMM_CH_SWAY: return PMM_Q_LENGTH;
	case PMM_CH_YAW:
	case PMM_CH_RUDDER: return PMM_Q_ANGLE;
	case PMM_CH_PROPELLER: return PMM_Q_REVOLUTIONS;
	case PMM_CH_YAW_RATE: return PMM_Q_RATE;
	case PMM_CH_X:
	case PMM_CH_Y: return PMM_Q_FORCE;
	case PMM_CH_N: return PMM_Q_MOMENT;
	default: return PMM_Q_NONE;
	}
}

/* [noise] and [offset]: per channel, in the channel's quantity (angles in
 * deg unless a unit is given). */
static int noise_key(struct reader *r, const char *name, const char *value, double *dst)
{
	static const char *const keys[] = {"speed", "sway", "yaw", "yaw_rate", "rudder", "propeller",
					   "eta", "X", "Y", "N"};
	/* yaw_rate: the rotating arm's rate channel (logged in mode H only) */
	int id = !strcmp(name, "yaw_rate") ? PMM_CH_YAW_RATE : logged_channel(name);
	if (id < 0 || id == PMM_CH_TIME)
		return bad_key(r, name, "speed, sway, yaw, yaw_rate, rudder, propeller, eta, X, Y, N");
	if (!once(r, name, keys, sizeof keys / sizeof keys[0]))
		return 0;
	pmm_dimension q = pmm_synth_channel_dimension(id);
	const char *unit = q == PMM_Q_ANGLE ? "deg" : pmm_units_si(q);
	if (!quantity(r, name, value, q, unit, &dst[id]))
		return 0;
	if (dst == r->p->noise && !(dst[id] >= 0))
		return bad_value(r, name, "a standard deviation must be >= 0");
	return 1;
}

static int channel_key(struct reader *r, const char *name, const char *value)
{
	int id = logged_channel(name);
	if (id < 0)
		return bad_key(r, name, "time, speed, sway, yaw, rudder, propeller, eta, X, Y, N "
					"(synth logs positions: no sway_velocity or yaw_rate)");
	char buf[512], *tok[4], msg[256];
	int n = pmm_cfg_tokens(value, tok, 3, buf, sizeof buf);
	if (n < 1)
		return bad_value(r, name, "expected: COLUMN [UNIT] [FACTOR], e.g. 'psi deg' or 'Fy kN -1'");
	pmm_dimension q = pmm_synth_channel_dimension(id);
	const char *unit = n >= 2 ? tok[1] : pmm_units_si(q);
	double uf, f = 1.0;
	if (pmm_units_factor(q, unit, &uf) != PMM_OK) {
		char known[160];
		snprintf(msg, sizeof msg, "unknown %s unit '%s' (expected one of: %s)",
			 pmm_units_dimension_name(q), unit, pmm_units_list(q, known, sizeof known));
		return bad_value(r, name, msg);
	}
	if (n == 3 && (pmm_cfg_number(tok[2], &f, msg, sizeof msg) != 0 || f == 0.0))
		return bad_value(r, name, "the third item is a non-zero factor (e.g. -1 to flip the sign)");
	if (!isfinite(uf * f) || uf * f == 0.0)
		return bad_value(r, name, "the factor times the unit is out of range");
	for (int i = 0; i < PMM_CH_COUNT; i++)
		if (i != id && r->p->channel[i].mapped && !strcmp(r->p->channel[i].column, tok[0]))
			return bad_value(r, name, "column name already used by another channel");
	pmm_channel *ch = &r->p->channel[id];
	if (ch->mapped)
		return bad_value(r, name, "given twice");
	ch->mapped = 1;
	snprintf(ch->column, sizeof ch->column, "%s", tok[0]);
	snprintf(ch->unit, sizeof ch->unit, "%s", unit);
	ch->factor = uf * f;
	ch->line = r->line;
	return 1;
}

static int analysis_key(struct reader *r, const char *name, const char *value)
{
	pmm_synth_plan *p = r->p;
	size_t len = strlen(p->analysis);
	int k = snprintf(p->analysis + len, sizeof p->analysis - len, "%s = %s\n", name, value);
	if (k < 0 || (size_t)k >= sizeof p->analysis - len)
		return bad_value(r, name, "[analysis] too long for the campaign file");
	if (!strcmp(name, "skip_periods"))
		p->has_skip_periods = 1;
	return 1;
}

/* ---- [mode X] grids ---- */

static int amplitude(struct reader *r, const char *name, const char *value, int kind,
		     pmm_dimension q, const char *unit, pmm_synth_list *l, int *have)
{
	if (*have && *have != kind)
		return bad_value(r, name, "an amplitude is given both dimensional and prime: give one");
	*have = kind;
	return list(r, name, value, kind == PMM_SYNTH_AMP_PRIME ? PMM_Q_NONE : q,
		    kind == PMM_SYNTH_AMP_PRIME ? "" : unit, l);
}

/* Which grid keys a mode takes: a key the mode does not use is an error. */
static int mode_uses(int mode, const char *name)
{
	const int dyn = pmm_mode_is_dynamic(mode);
	const unsigned mo = pmm_mode_motion(mode);
	const int sway = (mo & PMM_MOTION_SWAY) != 0, yaw = (mo & PMM_MOTION_YAW) != 0;
	if (!strcmp(name, "yaw_rate") || !strcmp(name, "radius"))
		return pmm_mode_find(mode)->varied == PMM_VARIED_YAW_RATE;
	if (!strcmp(name, "speed") || !strcmp(name, "eta") || !strcmp(name, "rudder") ||
	    !strcmp(name, "drift"))
		return 1;
	if (!strcmp(name, "frequency"))
		return dyn;
	if (!strcmp(name, "sway_amplitude") || !strcmp(name, "v_amplitude"))
		/* yaw alone: the strut's sway amplitude gives the heading */
		return sway || (yaw && !strcmp(name, "sway_amplitude"));
	if (!strcmp(name, "yaw_amplitude") || !strcmp(name, "r_amplitude"))
		return yaw;
	if (!strcmp(name, "phase"))
		return sway && yaw;
	if (!strcmp(name, "surge_amplitude") || !strcmp(name, "u_amplitude"))
		return (mo & PMM_MOTION_SURGE) != 0;
	return 0;
}

/* The keys mode_uses accepts, for the message. */
static const char *mode_keys(int mode)
{
	const unsigned mo = pmm_mode_motion(mode);
	if (pmm_mode_find(mode)->varied == PMM_VARIED_YAW_RATE)
		return "speed, eta, rudder, drift, yaw_rate or radius";
	if (!pmm_mode_is_dynamic(mode))
		return "speed, eta, rudder, drift";
	if ((mo & PMM_MOTION_SWAY) && (mo & PMM_MOTION_YAW))
		return "speed, eta, rudder, drift, frequency, sway_amplitude or v_amplitude, "
		       "yaw_amplitude or r_amplitude, phase";
	if (mo & PMM_MOTION_SWAY)
		return "speed, eta, rudder, drift, frequency, sway_amplitude or v_amplitude";
	if (mo & PMM_MOTION_YAW)
		return "speed, eta, rudder, drift, frequency, sway_amplitude, yaw_amplitude or r_amplitude";
	return "speed, eta, rudder, drift, frequency, surge_amplitude or u_amplitude";
}

static int grid_key(struct reader *r, const char *name, const char *value)
{
	pmm_synth_grid *g = r->grid;
	if (!mode_uses(g->mode, name))
		return bad_key(r, name, mode_keys(g->mode));
	if (!strcmp(name, "speed"))
		return list(r, name, value, PMM_Q_SPEED, "m/s", &g->speed);
	if (!strcmp(name, "eta"))
		return list(r, name, value, PMM_Q_NONE, "", &g->eta);
	if (!strcmp(name, "rudder"))
		return list(r, name, value, PMM_Q_ANGLE, "deg", &g->rudder);
	if (!strcmp(name, "drift"))
		return list(r, name, value, PMM_Q_ANGLE, "deg", &g->drift);
	if (!strcmp(name, "frequency"))
		return list(r, name, value, PMM_Q_FREQUENCY, "rad/s", &g->frequency);
	if (!strcmp(name, "phase"))
		return list(r, name, value, PMM_Q_ANGLE, "deg", &g->phase);
	if (!strcmp(name, "yaw_rate") || !strcmp(name, "radius")) {
		const int kind = name[0] == 'y' ? PMM_SYNTH_TURN_RATE : PMM_SYNTH_TURN_RADIUS;
		if (g->turn_kind && g->turn_kind != kind)
			return bad_value(r, name, "give the turn as yaw_rate or as radius, not both");
		g->turn_kind = kind;
		return kind == PMM_SYNTH_TURN_RATE ? list(r, name, value, PMM_Q_RATE, "deg/s", &g->turn)
						   : list(r, name, value, PMM_Q_LENGTH, "m", &g->turn);
	}
	int prime = name[1] == '_';  /* v_, r_, u_amplitude */
	int kind = prime ? PMM_SYNTH_AMP_PRIME : PMM_SYNTH_AMP_DIM;
	if (name[0] == 's' && name[1] == 'w')
		return amplitude(r, name, value, kind, PMM_Q_LENGTH, "m", &g->sway, &g->sway_kind);
	if (name[0] == 'v')
		return amplitude(r, name, value, kind, PMM_Q_LENGTH, "m", &g->sway, &g->sway_kind);
	if (name[0] == 'y' || name[0] == 'r')
		return amplitude(r, name, value, kind, PMM_Q_ANGLE, "deg", &g->yaw, &g->yaw_kind);
	return amplitude(r, name, value, kind, PMM_Q_LENGTH, "m", &g->surge, &g->surge_kind);
}

/* "[mode X]" or "[mode X NAME]": starts a grid. */
static int start_grid(struct reader *r, const char *section)
{
	const char *s = section + 5;
	while (*s == ' ')
		s++;
	int mode = *s & ~0x20;
	char msg[PMM_NAME_MAX + 200];
	if (!*s || (s[1] && s[1] != ' ') || !pmm_mode_name(mode)) {
		snprintf(msg, sizeof msg,
			 "unknown mode in [%s] (expected [mode X] or [mode X NAME] with X one of A "
			 "static drift, B static rudder, C pure sway, D yaw, E combined, F surge, "
			 "G static drift and rudder, H rotating arm)", section);
		return fail(r, PMM_EPARSE, msg);
	}
	if (r->p->ngrid == PMM_SYNTH_GRID_MAX) {
		snprintf(msg, sizeof msg, "more than %d [mode] sections (at [%s])", PMM_SYNTH_GRID_MAX,
			 section);
		return fail(r, PMM_EDATA, msg);
	}
	pmm_synth_grid *g = &r->p->grid[r->p->ngrid++];
	memset(g, 0, sizeof *g);
	g->mode = mode;
	snprintf(g->name, sizeof g->name, "%s", section);
	g->line = r->header_line;
	r->grid = g;
	return 1;
}

static int key_value(struct reader *r, const char *section, const char *name, const char *value)
{
	if (strcmp(section, r->section) != 0) {
		snprintf(r->section, sizeof r->section, "%s", section);
		r->grid = NULL;
		if (!strncmp(section, "mode ", 5) && !start_grid(r, section))
			return 0;
	}
	if (r->grid)
		return grid_key(r, name, value);
	if (!strcmp(section, "plan"))
		return plan_key(r, name, value);
	if (!strcmp(section, "ship"))
		return ship_key(r, name, value);
	if (!strcmp(section, "noise"))
		return noise_key(r, name, value, r->p->noise);
	if (!strcmp(section, "offset"))
		return noise_key(r, name, value, r->p->offset);
	if (!strcmp(section, "channels"))
		return channel_key(r, name, value);
	if (!strcmp(section, "analysis"))
		return analysis_key(r, name, value);
	char msg[PMM_NAME_MAX + 200];
	snprintf(msg, sizeof msg,
		 "unknown section [%s] (expected [plan], [ship], [noise], [offset], [channels], "
		 "[analysis] or [mode X])", section);
	return fail(r, PMM_EPARSE, msg);
}

static int handler(pmm_ini *ini, void *user, const char *section, const char *name,
		   const char *value)
{
	struct reader *r = user;
	r->line = ini->line;
	r->header_line = ini->section_line;
	r->continued = ini->continued;
	key_value(r, section, name, value);
	return r->status;
}

/* ---- checks ---- */

static int grid_check(const pmm_synth_plan *p, const pmm_synth_grid *g, pmm_error *err)
{
	const char *f = p->path[0] ? p->path : NULL;
	const char *why = NULL;
	const int m = g->mode;
	const unsigned mo = pmm_mode_motion(m);
	const int sway = (mo & PMM_MOTION_SWAY) != 0, yaw = (mo & PMM_MOTION_YAW) != 0;
	if (pmm_mode_is_dynamic(m) && g->frequency.n == 0 && !(p->frequency > 0))
		why = "is dynamic and needs a frequency (here or in [plan])";
	else if (sway && !g->sway_kind)
		why = "needs sway_amplitude (m) or v_amplitude (v'a)";
	else if (yaw && !sway && !g->sway_kind && !g->yaw_kind)
		why = "needs sway_amplitude (m), yaw_amplitude (deg) or r_amplitude (r'a)";
	else if (yaw && !sway && g->sway_kind && g->yaw_kind)
		why = "gives both a sway and a yaw amplitude: the heading follows the path, give one";
	else if (yaw && sway && !g->yaw_kind)
		why = "needs yaw_amplitude (deg) or r_amplitude (r'a)";
	else if ((mo & PMM_MOTION_SURGE) && !g->surge_kind)
		why = "needs surge_amplitude (m) or u_amplitude (u'a)";
	else if (pmm_mode_find(m)->varied == PMM_VARIED_YAW_RATE && !g->turn_kind)
		why = "is a rotating arm and needs yaw_rate (deg/s) or radius (m)";
	for (size_t k = 0; !why && k < g->turn.n; k++)
		if (!(g->turn.v[k] != 0))
			why = "yaw rates and radii must be nonzero (a straight run is mode A, B or G)";
	if (why)
		return pmm_error_set(err, PMM_EDATA, f, g->line, 0, "[%s] %s", g->name, why);
	const pmm_synth_list *pos[] = {&g->speed, &g->frequency, &g->sway, &g->surge};
	for (size_t i = 0; i < 4; i++)
		for (size_t k = 0; k < pos[i]->n; k++)
			if (!(pos[i]->v[k] > 0))
				return pmm_error_set(err, PMM_EDATA, f, g->line, 0,
						     "[%s]: speeds, frequencies and amplitudes must be > 0",
						     g->name);
	for (size_t k = 0; k < g->yaw.n; k++) {
		double psi = g->yaw_kind == PMM_SYNTH_AMP_DIM ? g->yaw.v[k] : 0.1;
		if (!(g->yaw.v[k] > 0) || !(psi < 0.5 * M_PI))
			return pmm_error_set(err, PMM_EDATA, f, g->line, 0,
					     "[%s]: yaw amplitudes must be > 0 and below 90 deg", g->name);
	}
	return PMM_OK;
}

int pmm_synth_plan_check(const pmm_synth_plan *p, pmm_error *err)
{
	if (!p)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	const char *f = p->path[0] ? p->path : NULL;
	const pmm_ship *s = &p->ship;
	const char *missing = !(s->lpp > 0) ? "lpp" : !(s->beam > 0) ? "beam"
		: !(s->draught > 0) ? "draught" : !(s->mass > 0) ? "mass" : !(s->rho > 0) ? "rho" : NULL;
	if (missing)
		return pmm_error_set(err, PMM_EDATA, f, 0, 0,
				     "[ship] needs a positive %s (lpp, beam, draught in m, mass in kg)", missing);
	if (s->iz > 0 && s->kzz > 0)
		return pmm_error_set(err, PMM_EDATA, f, 0, 0,
				     "[ship] gives both iz and radius_of_gyration: give one");
	if (!p->all_depths && p->depths.n == 0)
		return pmm_error_set(err, PMM_EDATA, f, 0, 0,
				     "[plan] needs depths = H/T, ... (or depths = all)");
	for (size_t i = 0; i < p->depths.n; i++)
		if (!(p->depths.v[i] > 1))
			return pmm_error_set(err, PMM_EDATA, f, 0, 0, "[plan] depths: h/T must be > 1");
	if (!(p->rate > 0) || !(p->static_duration > 0) || !(p->periods >= 1) ||
	    !(p->transient_periods >= 0) || !(p->tail_periods >= 0) || !(p->prop_rate >= 0))
		return pmm_error_set(err, PMM_EDATA, f, 0, 0,
				     "[plan] needs sampling_rate > 0, static_duration > 0, periods >= 1, "
				     "transient_periods >= 0, tail_periods >= 0, propeller_rate >= 0");
	if (!isnan(p->speed) && !(p->speed > 0))
		return pmm_error_set(err, PMM_EDATA, f, 0, 0, "[plan] speed must be > 0");
	if (!isnan(p->frequency) && !(p->frequency > 0))
		return pmm_error_set(err, PMM_EDATA, f, 0, 0, "[plan] frequency must be > 0");
	if (p->digits < 0 || p->digits > 17)
		return pmm_error_set(err, PMM_EDATA, f, 0, 0, "[plan] digits must be from 0 to 17");
	for (int i = 0; i < PMM_CH_COUNT; i++)
		if (!(p->noise[i] >= 0) || !isfinite(p->offset[i]))
			return pmm_error_set(err, PMM_EDATA, f, 0, 0,
					     "[noise] standard deviations must be >= 0, offsets finite");
	if (p->ngrid == 0)
		return pmm_error_set(err, PMM_EDATA, f, 0, 0,
				     "no runs: add [mode X] sections (X = A ... H) with their grids");
	for (size_t i = 0; i < p->ngrid; i++) {
		int st = grid_check(p, &p->grid[i], err);
		if (st != PMM_OK)
			return st;
	}
	return PMM_OK;
}

int pmm_synth_plan_read(const char *path, pmm_synth_plan **out, pmm_error *err)
{
	if (!path || !out)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "invalid arguments");
	*out = NULL;
	pmm_synth_plan *p = malloc(sizeof *p);
	if (!p)
		return pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
	pmm_synth_plan_default(p);
	snprintf(p->path, sizeof p->path, "%s", path);
	struct reader r = {.p = p, .path = path, .err = err, .status = PMM_OK};
	int st = pmm_ini_read(path, NULL, 1, handler, &r, err);
	if (st == PMM_OK)
		st = pmm_synth_plan_check(p, err);
	if (st != PMM_OK) {
		free(p);
		return st;
	}
	if (!p->name[0])
		snprintf(p->name, sizeof p->name, "%s", "simulated PMM campaign");
	*out = p;
	return PMM_OK;
}
