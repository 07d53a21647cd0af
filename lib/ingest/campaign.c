/* The campaign reader: an INI file (libinih) holding the model's particulars,
 * the channel map, the analysis settings and the runs, inline as [run ID]
 * sections and/or in a runs CSV named by [campaign] runs = FILE.
 *
 * The INI rules every reader shares (a key or section given twice, bounded
 * lines, the line of each key) are inifile.c's. Unknown sections and keys are
 * errors, because a misspelt key silently taking its default is how a wrong
 * drift angle ends up in a fitted derivative. */
#include "cfgvalue.h"
#include "csvtext.h"
#include "grow.h"
#include "inifile.h"
#include "textio.h"
#include "namematch.h"
#include "names.h"
#include "runtable.h"

#include <pmm/campaign.h>
#include <pmm/units.h>

#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define DEG (M_PI / 180.0)

static const char *const channel_keys[PMM_CH_COUNT] = {
	"time", "speed", "sway", "sway_velocity", "yaw", "yaw_rate", "rudder",
	"propeller", "eta", "X", "Y", "N"};

static const pmm_dimension channel_quantity[PMM_CH_COUNT] = {
	PMM_Q_TIME, PMM_Q_SPEED, PMM_Q_LENGTH, PMM_Q_SPEED, PMM_Q_ANGLE, PMM_Q_RATE,
	PMM_Q_ANGLE, PMM_Q_REVOLUTIONS, PMM_Q_NONE, PMM_Q_FORCE, PMM_Q_FORCE, PMM_Q_MOMENT};

const char *pmm_campaign_channel_key(pmm_channel_id id)
{
	return pmm_name_at(channel_keys, PMM_CH_COUNT, (int)id);
}

pmm_dimension pmm_campaign_channel_quantity(pmm_channel_id id)
{
	return (unsigned)id < PMM_CH_COUNT ? channel_quantity[id] : PMM_Q_NONE;
}

void pmm_campaign_analysis_default(pmm_analysis_opts *a, double lpp)
{
	a->harmonics = 3;
	a->skip_periods = 1.0;
	a->whole_periods = 1;
	a->frequency_search = 0.1;
	a->max_frequency_error = 0.02;
	a->min_snr = 20.0;
	a->max_higher_share = 0.25;
	a->max_step_ratio = 1.5;
	a->steady_skip = 0.1;
	a->steady_skip_fraction = 1;
	a->max_trend = 0.1;
	a->static_sway_tol = 0.005 * lpp;
	a->static_yaw_tol = 0.5 * DEG;
}

/* ---- parsing state ---- */

/* What the [ship] section gave, before it is checked and completed. */
struct ship_in {
	double lpp, beam, draught, mass, iz, kzz, xg, rho, scale;
	int has_iz, has_kzz, has_xg;
	long line_mass;
};

struct parse {
	pmm_campaign *c;
	const char *path;     /* the file being read (campaign or runs CSV) */
	long line;            /* line being parsed */
	int new_section;      /* the reader just passed a [section] line */
	long section_line;    /* the line of that [section] */
	const char *line_text; /* the line being parsed, as libinih holds it */
	size_t line_size;
	char runs_file[PMM_PATH_MAX];
	long runs_line;
	long runs_file_column; /* the runs list's 'file' column, 1-based; 0: none */
	struct ship_in ship;
	int has_inertia_removal;
	int analysis_lpp_pending;
	double steady_skip_value;
	pmm_run *cur;          /* the [run ...] section being read */
	pmm_test_condition *cur_cond; /* the [condition ...] section being read */
	size_t cond_cap;
	char cur_section[PMM_NAME_MAX];
	size_t run_cap;
	pmm_error *err;
	int status;
};

/* The column of the value on the current line, for messages: libinih's
 * value points into the line it was given. */
static long value_column(const struct parse *p, const char *value)
{
	uintptr_t v = (uintptr_t)value, t = (uintptr_t)p->line_text;
	return p->line_text && v >= t && v < t + p->line_size ? (long)(v - t) + 1 : 0;
}

static int bad_value(struct parse *p, const char *section, const char *name, const char *value,
		     const char *msg)
{
	if (p->status == PMM_OK) {
		pmm_error_set(p->err, PMM_EPARSE, p->path, p->line, value_column(p, value),
			      "[%s] %s: %s", section, name, msg);
		p->status = PMM_EPARSE;
	}
	return 0;
}

static int bad_key(struct parse *p, const char *section, const char *name, const char *known)
{
	if (p->status == PMM_OK) {
		pmm_error_set(p->err, PMM_EPARSE, p->path, p->line, 1,
			      "unknown key '%s' in [%s] (known keys: %s)", name, section, known);
		p->status = PMM_EPARSE;
	}
	return 0;
}

#define QTY(q, unit, dst)                                                            \
	do {                                                                         \
		if (pmm_cfg_quantity(value, (q), (unit), (dst), msg, sizeof msg) != 0) \
			return bad_value(p, section, name, value, msg);              \
	} while (0)

static int campaign_key(struct parse *p, const char *section, const char *name, const char *value)
{
	char msg[256];
	pmm_campaign *c = p->c;
	if (!strcmp(name, "name")) {
		snprintf(c->name, sizeof c->name, "%s", value);
	} else if (!strcmp(name, "runs")) {
		pmm_error pe = {0};
		if (pmm_text_path_check(value, "the file name", &pe) != PMM_OK)
			return bad_value(p, section, name, value, pe.text);
		snprintf(p->runs_file, sizeof p->runs_file, "%s", value);
		p->runs_line = p->line;
	} else if (!strcmp(name, "forces_include_inertia")) {
		if (pmm_cfg_flag(value, &c->forces_include_inertia, msg, sizeof msg))
			return bad_value(p, section, name, value, msg);
	} else if (!strcmp(name, "remove_inertia")) {
		if (pmm_cfg_flag(value, &c->remove_inertia, msg, sizeof msg))
			return bad_value(p, section, name, value, msg);
		p->has_inertia_removal = 1;
	} else if (!strcmp(name, "description")) {
		/* free text for people */
	} else {
		return bad_key(p, section, name,
			       "name, description, runs, forces_include_inertia, remove_inertia");
	}
	return 1;
}

static int ship_key(struct parse *p, const char *section, const char *name, const char *value)
{
	char msg[256];
	struct ship_in *s = &p->ship;
	if (!strcmp(name, "name"))
		snprintf(p->c->ship.name, sizeof p->c->ship.name, "%s", value);
	else if (!strcmp(name, "lpp"))
		QTY(PMM_Q_LENGTH, "m", &s->lpp);
	else if (!strcmp(name, "beam"))
		QTY(PMM_Q_LENGTH, "m", &s->beam);
	else if (!strcmp(name, "draught"))
		QTY(PMM_Q_LENGTH, "m", &s->draught);
	else if (!strcmp(name, "mass")) {
		QTY(PMM_Q_MASS, "kg", &s->mass);
		s->line_mass = p->line;
	} else if (!strcmp(name, "iz")) {
		QTY(PMM_Q_INERTIA, "kg*m^2", &s->iz);
		s->has_iz = 1;
	} else if (!strcmp(name, "radius_of_gyration")) {
		QTY(PMM_Q_LENGTH, "m", &s->kzz);
		s->has_kzz = 1;
	} else if (!strcmp(name, "xg")) {
		QTY(PMM_Q_LENGTH, "m", &s->xg);
		s->has_xg = 1;
	} else if (!strcmp(name, "rho"))
		QTY(PMM_Q_DENSITY, "kg/m^3", &s->rho);
	else if (!strcmp(name, "scale")) {
		if (pmm_cfg_number(value, &s->scale, msg, sizeof msg))
			return bad_value(p, section, name, value, msg);
	} else if (!strcmp(name, "note") || !strcmp(name, "cb")) {
		/* for people */
	} else
		return bad_key(p, section, name,
			       "name, lpp, beam, draught, mass, iz, radius_of_gyration, xg, rho, scale, cb, note");
	return 1;
}

static int channel_key(struct parse *p, const char *section, const char *name, const char *value)
{
	int id = -1;
	for (int i = 0; i < PMM_CH_COUNT; i++)
		if (!strcmp(name, channel_keys[i]))
			id = i;
	if (id < 0)
		return bad_key(p, section, name,
			       "time, speed, sway, sway_velocity, yaw, yaw_rate, rudder, propeller, eta, X, Y, N");
	char buf[512], *tok[4], msg[256];
	pmm_channel *dch = &p->c->channel[id];
	/* "COLUMN UNIT [FACTOR]" with a unit such as N*m is a logged column;
	 * "1.85*Y1 - 1.85*Y2" or "Y1 + Y2" a derived channel */
	int nt = pmm_cfg_tokens(value, tok, 3, buf, sizeof buf);
	double uf0;
	int logged = (nt == 1 && !strpbrk(value, "+*")) || ((nt == 2 || nt == 3) &&
				 pmm_units_factor(channel_quantity[id], tok[1], &uf0) == PMM_OK);
	if (!logged && (strpbrk(value, "+*") || strstr(value, " - "))) {
		/* a derived channel: parsed when the [gauges] are all known */
		if (strlen(value) >= sizeof dch->expr)
			return bad_value(p, section, name, value, "the expression is too long");
		dch->mapped = 1;
		dch->nterm = -1;
		snprintf(dch->expr, sizeof dch->expr, "%s", value);
		dch->line = p->line;
		return 1;
	}
	int n = pmm_cfg_tokens(value, tok, 3, buf, sizeof buf);
	if (n < 1)
		return bad_value(p, section, name, value,
				 "expected: COLUMN [UNIT] [FACTOR], e.g. 'psi deg' or 'Fy kN -1'");
	pmm_channel *ch = &p->c->channel[id];
	pmm_dimension q = channel_quantity[id];
	const char *unit = n >= 2 ? tok[1] : pmm_units_si(q);
	double uf, f = 1.0;
	if (pmm_units_factor(q, unit, &uf) != PMM_OK) {
		char list[160];
		snprintf(msg, sizeof msg, "unknown %s unit '%s' (expected one of: %s)",
			 pmm_units_dimension_name(q), unit, pmm_units_list(q, list, sizeof list));
		return bad_value(p, section, name, value, msg);
	}
	if (n == 3 && (pmm_cfg_number(tok[2], &f, msg, sizeof msg) != 0 || f == 0.0))
		return bad_value(p, section, name, value,
				 "the third item is a non-zero factor (e.g. -1 to flip the sign)");
	if (!isfinite(uf * f) || uf * f == 0.0)
		return bad_value(p, section, name, value, "the factor times the unit is out of range");
	ch->mapped = 1;
	snprintf(ch->column, sizeof ch->column, "%s", tok[0]);
	snprintf(ch->unit, sizeof ch->unit, "%s", unit);
	ch->unit_given = n >= 2;
	ch->factor = uf * f;
	ch->line = p->line;
	return 1;
}

/* The keys of [analysis] (docs/campaign-format.md), in the order the
 * unknown-key message lists them: each key's kind, its field in
 * pmm_analysis_opts, its unit (the default unit of a quantity; what a bare
 * number means otherwise) and the range a number must lie in. */
enum analysis_kind {
	AK_NUMBER,   /* a plain number in [lo, hi] (open ends as flagged) into a double */
	AK_WHOLE,    /* a whole number in [lo, hi] into an int */
	AK_FLAG,     /* yes/no into an int */
	AK_QUANTITY, /* a number with an optional unit of dimension q into a double, in SI */
	AK_SKIP      /* steady_skip: a duration ("5 s") or a share of the record ("10 %") */
};

struct analysis_keydef {
	const char *name;
	enum analysis_kind kind;
	pmm_dimension q;
	const char *unit;
	size_t offset;
	double lo, hi;
	unsigned char lo_open, hi_open;
	const char *expected; /* the message when the value is out of range */
};

#define AOFF(field) offsetof(pmm_analysis_opts, field)
static const struct analysis_keydef analysis_keys[] = {
	{"harmonics", AK_WHOLE, 0, "", AOFF(harmonics), 1, 8, 0, 0, "expected a whole number from 1 to 8"},
	{"skip_periods", AK_NUMBER, 0, "periods", AOFF(skip_periods), 0, INFINITY, 0, 0, "expected a number >= 0"},
	{"whole_periods", AK_FLAG, 0, "", AOFF(whole_periods), 0, 0, 0, 0, NULL},
	{"frequency_search", AK_NUMBER, 0, "", AOFF(frequency_search), 0, 0.5, 1, 1,
	 "expected a number in (0, 0.5)"},
	{"max_frequency_error", AK_NUMBER, 0, "", AOFF(max_frequency_error), 0, INFINITY, 0, 0,
	 "expected a number >= 0"},
	{"min_snr", AK_NUMBER, 0, "", AOFF(min_snr), 0, INFINITY, 0, 0, "expected a number >= 0"},
	{"max_higher_share", AK_NUMBER, 0, "", AOFF(max_higher_share), 0, INFINITY, 0, 0, "expected a number >= 0"},
	{"max_step_ratio", AK_NUMBER, 0, "", AOFF(max_step_ratio), 1, INFINITY, 1, 0, "expected a number > 1"},
	{"steady_skip", AK_SKIP, PMM_Q_TIME, "s", AOFF(steady_skip), 0, 0, 0, 0,
	 "expected a duration ('5 s') or a share of the record ('10 %')"},
	{"max_trend", AK_NUMBER, 0, "", AOFF(max_trend), 0, INFINITY, 0, 0, "expected a number >= 0"},
	{"static_sway_tolerance", AK_QUANTITY, PMM_Q_LENGTH, "m", AOFF(static_sway_tol), 0, 0, 0, 0, NULL},
	{"static_yaw_tolerance", AK_QUANTITY, PMM_Q_ANGLE, "deg", AOFF(static_yaw_tol), 0, 0, 0, 0, NULL},
};
#undef AOFF
#define N_ANALYSIS_KEYS (sizeof analysis_keys / sizeof analysis_keys[0])

static int in_range(const struct analysis_keydef *k, double v)
{
	return (k->lo_open ? v > k->lo : v >= k->lo) && (k->hi_open ? v < k->hi : v <= k->hi);
}

/* steady_skip: "10 %" is a fraction of the record, "5 s" (or a bare number) seconds */
static int steady_skip_value(pmm_analysis_opts *a, const char *value)
{
	char buf[128], *tok[3], msg[256];
	double v, f;
	int n = pmm_cfg_tokens(value, tok, 2, buf, sizeof buf);
	if (n < 1 || n > 2 || pmm_cfg_number(tok[0], &v, msg, sizeof msg) != 0 || v < 0)
		return -1;
	if (n == 2 && !strcmp(tok[1], "%") && v < 100) {
		a->steady_skip = v / 100.0;
		a->steady_skip_fraction = 1;
		return 0;
	}
	if (pmm_units_factor(PMM_Q_TIME, n == 2 ? tok[1] : "s", &f) != PMM_OK)
		return -1;
	a->steady_skip = v * f;
	a->steady_skip_fraction = 0;
	return 0;
}

static int analysis_key(struct parse *p, const char *section, const char *name, const char *value)
{
	const struct analysis_keydef *k = NULL;
	for (size_t i = 0; i < N_ANALYSIS_KEYS && !k; i++)
		if (!strcmp(name, analysis_keys[i].name))
			k = &analysis_keys[i];
	if (!k) {
		char known[512] = "";
		for (size_t i = 0; i < N_ANALYSIS_KEYS; i++) {
			size_t len = strlen(known);
			snprintf(known + len, sizeof known - len, "%s%s", i ? ", " : "", analysis_keys[i].name);
		}
		return bad_key(p, section, name, known);
	}
	char msg[256];
	char *field = (char *)&p->c->analysis + k->offset;
	double v;
	switch (k->kind) {
	case AK_FLAG:
		if (pmm_cfg_flag(value, (int *)(void *)field, msg, sizeof msg))
			return bad_value(p, section, name, value, msg);
		return 1;
	case AK_SKIP:
		if (steady_skip_value(&p->c->analysis, value))
			return bad_value(p, section, name, value, k->expected);
		return 1;
	case AK_QUANTITY:
		if (pmm_cfg_quantity(value, k->q, k->unit, (double *)(void *)field, msg, sizeof msg) != 0)
			return bad_value(p, section, name, value, msg);
		if (k->offset == offsetof(pmm_analysis_opts, static_sway_tol))
			p->analysis_lpp_pending = 0; /* given: not the default share of Lpp */
		return 1;
	case AK_NUMBER:
	case AK_WHOLE:
		if (pmm_cfg_number(value, &v, msg, sizeof msg) != 0)
			return bad_value(p, section, name, value, msg);
		if ((k->kind == AK_WHOLE && v != floor(v)) || !in_range(k, v))
			return bad_value(p, section, name, value, k->expected);
		if (k->kind == AK_WHOLE)
			*(int *)(void *)field = (int)v;
		else
			*(double *)(void *)field = v;
		return 1;
	}
	return 1;
}

/* ---- gauges, derived channels and preprocessing ---- */

static int gauge_key(struct parse *p, const char *section, const char *name, const char *value)
{
	pmm_campaign *c = p->c;
	char buf[512], *tok[4], msg[256], list[160];
	if (c->ngauge == PMM_GAUGE_MAX)
		return bad_value(p, section, name, value, "too many gauges (at most 8)");
	if (strlen(name) >= sizeof c->gauge[0].name || !(isalpha((unsigned char)name[0]) || name[0] == '_'))
		return bad_value(p, section, name, value, "a gauge name is a short identifier (Y1, Fy_aft)");
	for (int g = 0; g < c->ngauge; g++)
		if (!strcmp(c->gauge[g].name, name))
			return bad_value(p, section, name, value, "this gauge is defined twice");
	int n = pmm_cfg_tokens(value, tok, 3, buf, sizeof buf);
	if (n < 2)
		return bad_value(p, section, name, value,
				 "expected: COLUMN UNIT [FACTOR], e.g. 'Fy_fore kgf' (a force or moment unit)");
	pmm_gauge *g = &c->gauge[c->ngauge];
	double uf, f = 1.0;
	if (pmm_units_factor(PMM_Q_FORCE, tok[1], &uf) == PMM_OK)
		g->q = PMM_Q_FORCE;
	else if (pmm_units_factor(PMM_Q_MOMENT, tok[1], &uf) == PMM_OK)
		g->q = PMM_Q_MOMENT;
	else {
		char l2[160];
		snprintf(msg, sizeof msg, "unknown gauge unit '%s' (a force: %s; or a moment: %s)", tok[1],
			 pmm_units_list(PMM_Q_FORCE, list, sizeof list), pmm_units_list(PMM_Q_MOMENT, l2, sizeof l2));
		return bad_value(p, section, name, value, msg);
	}
	if (n == 3 && (pmm_cfg_number(tok[2], &f, msg, sizeof msg) != 0 || f == 0.0))
		return bad_value(p, section, name, value, "the third item is a non-zero factor");
	snprintf(g->name, sizeof g->name, "%s", name);
	snprintf(g->column, sizeof g->column, "%s", tok[0]);
	snprintf(g->unit, sizeof g->unit, "%s", tok[1]);
	g->factor = uf * f;
	g->line = p->line;
	c->ngauge++;
	return 1;
}

/* Parses "1.85*Y1 - 1.85*Y2", "Y1 + Y2", "Y1*0.5": a sum of gauges with
 * optional coefficients on either side. Returns 0, or -1 with msg. */
static int parse_expression(const pmm_campaign *c, pmm_channel *ch, char *msg, size_t msgsize)
{
	const char *p = ch->expr;
	int first = 1;
	ch->nterm = 0;
	for (;;) {
		while (*p == ' ' || *p == '\t')
			p++;
		if (!*p)
			break;
		double sign = 1.0, coef = 1.0;
		if (*p == '+' || *p == '-') {
			sign = *p == '-' ? -1.0 : 1.0;
			p++;
			while (*p == ' ' || *p == '\t')
				p++;
		} else if (!first) {
			snprintf(msg, msgsize, "expected + or - before '%s'", p);
			return -1;
		}
		char *end;
		if (isdigit((unsigned char)*p) || *p == '.') {
			coef = strtod(p, &end);
			p = end;
			while (*p == ' ' || *p == '\t')
				p++;
			if (*p != '*') {
				snprintf(msg, msgsize, "expected '*' after the coefficient %g", coef);
				return -1;
			}
			p++;
			while (*p == ' ' || *p == '\t')
				p++;
		}
		const char *nm = p;
		while (isalnum((unsigned char)*p) || *p == '_')
			p++;
		if (p == nm) {
			snprintf(msg, msgsize, "expected a gauge name at '%s'", nm);
			return -1;
		}
		int g = -1;
		for (int k = 0; k < c->ngauge; k++)
			if (strlen(c->gauge[k].name) == (size_t)(p - nm) && !strncmp(c->gauge[k].name, nm, (size_t)(p - nm)))
				g = k;
		if (g < 0) {
			snprintf(msg, msgsize, "'%.*s' is not a gauge of [gauges] (define it: %.*s = COLUMN UNIT)",
				 (int)(p - nm), nm, (int)(p - nm), nm);
			return -1;
		}
		while (*p == ' ' || *p == '\t')
			p++;
		if (*p == '*') {
			p++;
			coef *= strtod(p, &end);
			if (end == p) {
				snprintf(msg, msgsize, "expected a coefficient after '*'");
				return -1;
			}
			p = end;
		}
		if (ch->nterm == 8) {
			snprintf(msg, msgsize, "at most 8 terms");
			return -1;
		}
		if (!isfinite(coef)) {
			snprintf(msg, msgsize, "a coefficient is not finite");
			return -1;
		}
		ch->term[ch->nterm] = g;
		ch->coef[ch->nterm++] = sign * coef;
		first = 0;
	}
	if (ch->nterm == 0) {
		snprintf(msg, msgsize, "an empty expression");
		return -1;
	}
	return 0;
}

/* The derived channels, once every gauge is known. A logged channel mapped
 * to a bare gauge name (Y = Y1) is a derived channel of one term. */
static int finish_channels(struct parse *p)
{
	pmm_campaign *c = p->c;
	for (int id = 0; id < PMM_CH_COUNT; id++) {
		pmm_channel *ch = &c->channel[id];
		if (ch->mapped && ch->nterm == 0 && !ch->unit_given)
			for (int g = 0; g < c->ngauge; g++)
				if (!strcmp(c->gauge[g].name, ch->column)) {
					/* both PMM_NAME_MAX: the column's text and its NUL fit */
					memcpy(ch->expr, ch->column, sizeof ch->expr);
					ch->nterm = -1;
				}
		if (ch->nterm != -1)
			continue;
		char msg[256];
		if (id != PMM_CH_X && id != PMM_CH_Y && id != PMM_CH_N)
			return pmm_error_set(p->err, PMM_EPARSE, p->path, ch->line, 0,
					     "[channels] %s: only X, Y and N can be derived from gauges",
					     pmm_campaign_channel_key(id));
		if (parse_expression(c, ch, msg, sizeof msg) != 0)
			return pmm_error_set(p->err, PMM_EPARSE, p->path, ch->line, 0, "[channels] %s = %s: %s",
					     pmm_campaign_channel_key(id), ch->expr, msg);
		ch->factor = 1.0;
		snprintf(ch->unit, sizeof ch->unit, "%s", pmm_units_si(pmm_campaign_channel_quantity(id)));
	}
	return PMM_OK;
}

/* zero_window = T0 T1 [unit] and zero = RUN or FILE, in [preprocess] or a run. */
static int zero_set(pmm_preprocess *pre, const char *dir, const char *key, const char *value, char *msg,
		    size_t msgsize)
{
	if (!strcmp(key, "zero_window")) {
		char buf[128], *tok[4];
		int n = pmm_cfg_tokens(value, tok, 3, buf, sizeof buf);
		double a, b, f = 1.0;
		if (n < 2 || pmm_cfg_number(tok[0], &a, msg, msgsize) || pmm_cfg_number(tok[1], &b, msg, msgsize) ||
		    (n == 3 && pmm_units_factor(PMM_Q_TIME, tok[2], &f) != PMM_OK) || !(b * f > a * f)) {
			snprintf(msg, msgsize, "expected the start and end of the window at rest, 'T0 T1 [s]' with T1 > T0");
			return -1;
		}
		pre->zero_t0 = a * f;
		pre->zero_t1 = b * f;
		return 0;
	}
	if (!strcmp(key, "zero")) {
		if (!*value) {
			snprintf(msg, msgsize, "expected a zero run's id or log file");
			return -1;
		}
		/* kept as written: a run id is resolved when the runs are known */
		snprintf(pre->zero, sizeof pre->zero, "%s", value);
		(void)dir;
		return 0;
	}
	return -2;
}

static int preprocess_key(struct parse *p, const char *section, const char *name, const char *value)
{
	char msg[256];
	pmm_preprocess *pre = &p->c->pre;
	int st = zero_set(pre, p->c->dir, name, value, msg, sizeof msg);
	if (st == 0)
		return 1;
	if (st == -1)
		return bad_value(p, section, name, value, msg);
	if (!strcmp(name, "dynamometer_x")) {
		QTY(PMM_Q_LENGTH, "m", &pre->dynamometer_x);
		return 1;
	}
	if (!strcmp(name, "lowpass")) {
		double f;
		char buf[64], *tok[3];
		int n = pmm_cfg_tokens(value, tok, 2, buf, sizeof buf);
		if (n < 1 || pmm_cfg_number(tok[0], &f, msg, sizeof msg) || !(f > 0) ||
		    (n == 2 && strcmp(tok[1], "Hz")))
			return bad_value(p, section, name, value, "expected a cut-off frequency in Hz, e.g. '2 Hz'");
		pre->lowpass = f;
		return 1;
	}
	if (!strcmp(name, "decimate")) {
		double k;
		if (pmm_cfg_number(value, &k, msg, sizeof msg) || k != floor(k) || k < 1 || k > 1000)
			return bad_value(p, section, name, value, "expected a whole number of samples from 1 to 1000");
		pre->decimate = (int)k;
		return 1;
	}
	if (!strncmp(name, "offset_", 7))
		for (int id = 0; id < PMM_CH_COUNT; id++)
			if (!strcmp(name + 7, channel_keys[id]) && id != PMM_CH_TIME) {
				pmm_dimension q = channel_quantity[id];
				QTY(q, pmm_units_si(q), &pre->offset[id]);
				return 1;
			}
	return bad_key(p, section, name,
		       "zero_window, zero, dynamometer_x, lowpass, decimate, offset_CHANNEL (offset_X, "
		       "offset_Y, offset_N, offset_sway, offset_yaw, ...)");
}

/* A zero named by run id becomes that run's log; otherwise a file relative
 * to the campaign. */
static void resolve_zero(const pmm_campaign *c, char *zero, size_t size)
{
	if (!zero[0])
		return;
	const pmm_run *z = pmm_campaign_find_run(c, zero);
	char path[2 * PMM_PATH_MAX + 2];
	if (z)
		snprintf(path, sizeof path, "%s", z->file);
	else if (zero[0] == '/' || !c->dir[0])
		snprintf(path, sizeof path, "%s", zero);
	else
		snprintf(path, sizeof path, "%s/%s", c->dir, zero);
	if ((size_t)snprintf(zero, size, "%s", path) >= size)
		zero[size - 1] = '\0';  /* too long a path: the open will say so */
}

/* ---- the layout of the run logs ([logs], or per run) ---- */

enum { LOGS_SKIP = 1, LOGS_HEADER = 2, LOGS_UNITS = 4, LOGS_SEP = 8, LOGS_DEC = 16, LOGS_ENC = 32 };

static const char logs_keys[] =
	"header_line, skip_lines, header, units_row, separator, decimal, encoding";

/* The layout keys that choose among spellings (matched ignoring case):
 * each spelling's value, the key's bit and the message for any other. */
struct logs_spelling {
	const char *spelling;
	int value;
};
static const struct logs_choice {
	const char *key;
	unsigned mask;
	const char *expected;
	struct logs_spelling opt[12]; /* NULL-ended */
} logs_choices[] = {
	{"header", LOGS_HEADER, "expected 'none' (columns known by number: time = #1 s) or 'yes'",
	 {{"none", 1}, {"no", 1}, {"yes", 0}, {"first", 0}}},
	{"separator", LOGS_SEP, "expected comma, semicolon, tab, whitespace or auto",
	 {{"auto", 0}, {"detect", 0}, {",", ','}, {"comma", ','}, {"semicolon", ';'}, {"tab", '\t'}, {"\\t", '\t'},
	  {"whitespace", ' '}, {"blank", ' '}, {"blanks", ' '}, {"space", ' '}}},
	{"decimal", LOGS_DEC, "expected ',' (decimal comma) or '.' (decimal point)",
	 {{",", ','}, {"comma", ','}, {".", '.'}, {"point", '.'}}},
	{"encoding", LOGS_ENC, "expected utf-8 or latin1",
	 {{"latin1", 1}, {"latin-1", 1}, {"iso-8859-1", 1}, {"iso8859-1", 1}, {"utf-8", 0}, {"utf8", 0}}},
};

/* Puts a chosen value in the field of the key whose bit is which. */
static void logs_put(pmm_series_format *f, unsigned which, int v)
{
	switch (which) {
	case LOGS_HEADER: f->no_header = v; break;
	case LOGS_SEP: f->separator = (char)v; break;
	case LOGS_DEC: f->decimal = (char)v; break;
	default: f->latin1 = v; break; /* LOGS_ENC */
	}
}

/* Sets one layout key. Returns 0, -1 (bad value, msg says why) or -2 (not a
 * layout key). */
static int logs_set(pmm_series_format *f, unsigned *mask, const char *key, const char *value,
		    char *msg, size_t msgsize)
{
	if (!strcmp(key, "header_line") || !strcmp(key, "skip_lines")) {
		double v;
		int line = key[0] == 'h';
		if (pmm_cfg_number(value, &v, msg, msgsize) != 0 || v != floor(v) || v < line ||
		    v > 1e6) {
			snprintf(msg, msgsize, "expected a whole number %s", line ? ">= 1 (the header's line)"
										  : ">= 0 (lines before the header)");
			return -1;
		}
		f->skip_lines = (long)v - line;
		*mask |= LOGS_SKIP;
		return 0;
	}
	if (!strcmp(key, "units_row")) {
		if (pmm_cfg_flag(value, &f->units_row, msg, msgsize) != 0)
			return -1;
		*mask |= LOGS_UNITS;
		return 0;
	}
	for (size_t k = 0; k < sizeof logs_choices / sizeof logs_choices[0]; k++) {
		const struct logs_choice *c = &logs_choices[k];
		if (strcmp(key, c->key))
			continue;
		for (const struct logs_spelling *o = c->opt; o->spelling; o++)
			if (!strcasecmp(value, o->spelling)) {
				logs_put(f, c->mask, o->value);
				*mask |= c->mask;
				return 0;
			}
		snprintf(msg, msgsize, "%s", c->expected);
		return -1;
	}
	return -2;
}

static int logs_key(struct parse *p, const char *section, const char *name, const char *value)
{
	char msg[256];
	unsigned mask = 0;
	int st = logs_set(&p->c->logs, &mask, name, value, msg, sizeof msg);
	if (st == -2)
		return bad_key(p, section, name, logs_keys);
	if (st == -1)
		return bad_value(p, section, name, value, msg);
	return 1;
}

/* A run's layout: its own keys over the campaign's [logs]. */
static void merge_logs(const pmm_series_format *camp, pmm_run *r)
{
	pmm_series_format *f = &r->logs;
	unsigned m = r->logs_set;
	if (!(m & LOGS_SKIP))
		f->skip_lines = camp->skip_lines;
	if (!(m & LOGS_HEADER))
		f->no_header = camp->no_header;
	if (!(m & LOGS_UNITS))
		f->units_row = camp->units_row;
	if (!(m & LOGS_SEP))
		f->separator = camp->separator;
	if (!(m & LOGS_DEC))
		f->decimal = camp->decimal;
	if (!(m & LOGS_ENC))
		f->latin1 = camp->latin1;
}

/* ---- runs ---- */

/* Sets one run parameter. unit is the unit given in a runs-CSV header
 * ("drift [deg]"), or NULL to use the value's own or the default unit.
 * Returns 0, -1 (bad value, msg says why) or -2 (unknown key). */
static int run_set(pmm_run *r, const char *dir, const char *key, const char *value,
		   const char *unit, char *msg, size_t msgsize)
{
	struct {
		const char *key;
		pmm_dimension q;
		const char *def;
		double *dst;
	} const num[] = {
		{"h_T", PMM_Q_NONE, "", &r->h_T},
		{"speed", PMM_Q_SPEED, "m/s", &r->speed},
		{"drift", PMM_Q_ANGLE, "deg", &r->drift},
		{"rudder", PMM_Q_ANGLE, "deg", &r->rudder},
		{"eta", PMM_Q_NONE, "", &r->eta},
		{"propeller_rate", PMM_Q_REVOLUTIONS, "rps", &r->propeller_rate},
		{"sway_amplitude", PMM_Q_LENGTH, "m", &r->sway_amplitude},
		{"yaw_amplitude", PMM_Q_ANGLE, "deg", &r->yaw_amplitude},
		{"surge_amplitude", PMM_Q_LENGTH, "m", &r->surge_amplitude},
		{"frequency", PMM_Q_FREQUENCY, "rad/s", &r->omega},
		{"yaw_rate", PMM_Q_RATE, "deg/s", &r->yaw_rate},
		{"radius", PMM_Q_LENGTH, "m", &r->radius},
	};
	if (!strcmp(key, "file")) {
		if (!*value) {
			snprintf(msg, msgsize, "expected a file name");
			return -1;
		}
		pmm_error pe = {0};
		if (pmm_text_path_check(value, "the file name", &pe) != PMM_OK) {
			snprintf(msg, msgsize, "%.200s", pe.text);
			return -1;
		}
		if (value[0] == '/' || !*dir)
			snprintf(r->file, sizeof r->file, "%s", value);
		else
			snprintf(r->file, sizeof r->file, "%s/%s", dir, value);
		return 0;
	}
	if (!strcmp(key, "mode")) {
		if (strlen(value) != 1 || !pmm_mode_name(value[0] & ~0x20)) {
			snprintf(msg, msgsize,
				 "unknown mode '%s' (expected A static drift, B static rudder, C pure sway, "
				 "D yaw, E combined sway and yaw, F surge, G static drift and rudder, "
				 "H rotating arm)", value);
			return -1;
		}
		r->mode = value[0] & ~0x20;
		return 0;
	}
	if (!strcmp(key, "note") || !strcmp(key, "id"))
		return 0;
	int tst = pmm_run_table_set(r, key, value, unit, msg, msgsize);
	if (tst != -2)
		return tst;
	if (!strcmp(key, "input")) {
		static const char *const kinds[] = {"log", "cycle", "fourier"};
		for (int k = 0; k < 3; k++)
			if (!strcasecmp(value, kinds[k])) {
				r->input = k;
				return 0;
			}
		snprintf(msg, msgsize, "expected log (a time series), cycle (one averaged cycle) or fourier "
			 "(a table of Fourier coefficients)");
		return -1;
	}
	int lst = logs_set(&r->logs, &r->logs_set, key, value, msg, msgsize);
	if (lst != -2)
		return lst;
	lst = zero_set(&r->pre, dir, key, value, msg, msgsize);
	if (lst != -2) {
		r->zero_set |= lst == 0 ? (key[4] == '_' ? 1 : 2) : 0;
		return lst;
	}
	if (!strcmp(key, "condition")) {
		if (strlen(value) >= sizeof r->condition) {
			snprintf(msg, msgsize, "a condition name of at most %zu characters", sizeof r->condition - 1);
			return -1;
		}
		snprintf(r->condition, sizeof r->condition, "%s", value);
		return 0;
	}
	if (!strcmp(key, "eta"))
		r->eta_given = 1;
	if (!strcmp(key, "repeat")) {
		if (strlen(value) >= sizeof r->repeat) {
			snprintf(msg, msgsize, "a repeat group name of at most %zu characters", sizeof r->repeat - 1);
			return -1;
		}
		snprintf(r->repeat, sizeof r->repeat, "%s", value);
		return 0;
	}
	for (size_t i = 0; i < sizeof num / sizeof num[0]; i++) {
		if (strcmp(key, num[i].key))
			continue;
		if (unit) {
			double v, f;
			if (pmm_cfg_number(value, &v, msg, msgsize))
				return -1;
			if (pmm_units_factor(num[i].q, unit, &f) != PMM_OK) {
				char list[160];
				snprintf(msg, msgsize, "unknown %s unit '%s' (expected one of: %s)",
					 pmm_units_dimension_name(num[i].q), unit, pmm_units_list(num[i].q, list, sizeof list));
				return -1;
			}
			if (!isfinite(v * f)) {
				snprintf(msg, msgsize, "'%s %s' is out of range in SI units", value, unit);
				return -1;
			}
			*num[i].dst = v * f;
			return 0;
		}
		return pmm_cfg_quantity(value, num[i].q, num[i].def, num[i].dst, msg, msgsize);
	}
	return -2;
}

static const char run_keys[] =
	"file, mode, h_T, speed, drift, rudder, eta, propeller_rate, condition, sway_amplitude, yaw_amplitude, "
	"surge_amplitude, frequency, yaw_rate, radius, repeat, note, header_line, skip_lines, header, units_row, separator, "
	"decimal, encoding, zero_window, zero, input, X, Y, N, X', Y', N', sd_X, sd_Y, sd_N, sd_X', sd_Y', "
	"sd_N', samples";

/* Room for one more of n elements in arr (pmm_grow), or NULL with the
 * out-of-memory error set (arr is kept). */
static void *grow(struct parse *p, void *arr, size_t n, size_t *cap, size_t size, size_t first)
{
	void *a = pmm_grow(arr, n, cap, size, first);
	if (!a) {
		pmm_error_set(p->err, PMM_ENOMEM, p->path, p->line, 0, "out of memory");
		p->status = PMM_ENOMEM;
	}
	return a;
}

static pmm_run *new_run(struct parse *p, const char *id)
{
	pmm_campaign *c = p->c;
	for (size_t i = 0; i < c->nrun; i++)
		if (!strcmp(c->run[i].id, id)) {
			pmm_error_set(p->err, PMM_EDATA, p->path, p->line, 0,
				      "run '%s' is defined twice (first in %s line %ld)", id,
				      c->run[i].source, c->run[i].line);
			p->status = PMM_EDATA;
			return NULL;
		}
	pmm_run *runs = grow(p, c->run, c->nrun, &p->run_cap, sizeof *runs, 32);
	if (!runs)
		return NULL;
	c->run = runs;
	pmm_run *r = &c->run[c->nrun++];
	memset(r, 0, sizeof *r);
	snprintf(r->id, sizeof r->id, "%s", id);
	r->mode = 0;
	r->h_T = NAN;
	r->speed = NAN;
	r->eta = 1.0;
	r->propeller_rate = NAN;
	r->omega = NAN;
	snprintf(r->source, sizeof r->source, "%s", p->path);
	r->line = p->line;
	return r;
}

static int run_key(struct parse *p, const char *section, const char *name, const char *value)
{
	char msg[256];
	int st = run_set(p->cur, p->c->dir, name, value, NULL, msg, sizeof msg);
	if (st == -2)
		return bad_key(p, section, name, run_keys);
	if (st == -1)
		return bad_value(p, section, name, value, msg);
	if (pmm_run_table_key(name) && !p->cur->table.line) {
		p->cur->table.line = p->line;
		p->cur->table.column = value_column(p, value);
	}
	return 1;
}

/* ---- test conditions ([conditions], [condition NAME]; the rules are
 * lib/condition.c's) ---- */

static int conditions_key(struct parse *p, const char *section, const char *name, const char *value)
{
	char msg[256];
	double v;
	double *dst = !strcmp(name, "speed_tolerance")   ? &p->c->conditions.speed_tolerance
		      : !strcmp(name, "group_tolerance") ? &p->c->conditions.group_tolerance
							 : NULL;
	if (!dst)
		return bad_key(p, section, name, "speed_tolerance, group_tolerance");
	/* relative: a plain fraction (0.02) or a percentage (2 %) */
	char buf[128], *tok[3];
	int n = pmm_cfg_tokens(value, tok, 3, buf, sizeof buf);
	if (n < 1 || n > 2 || pmm_cfg_number(tok[0], &v, msg, sizeof msg) || (n == 2 && strcmp(tok[1], "%")))
		return bad_value(p, section, name, value, "expected a relative tolerance: a fraction (0.02) or a "
							  "percentage (2 %)");
	if (n == 2)
		v /= 100;
	if (!(v > 0 && v < 0.5))
		return bad_value(p, section, name, value, "expected a tolerance above 0 and below 50 %");
	*dst = v;
	return 1;
}

static pmm_test_condition *new_condition(struct parse *p, const char *name)
{
	pmm_campaign *c = p->c;
	while (*name == ' ')
		name++;
	/* a section given twice is the INI reader's error */
	const char *why = !*name ? "a [condition] section needs a name: [condition NAME]"
			  : strlen(name) >= sizeof c->cond->name ? "a condition name is too long" : NULL;
	if (why) {
		pmm_error_set(p->err, PMM_EPARSE, p->path, p->section_line, 1, "[condition %s]: %s", name, why);
		p->status = PMM_EPARSE;
		return NULL;
	}
	pmm_test_condition *conds = grow(p, c->cond, c->ncond, &p->cond_cap, sizeof *conds, 8);
	if (!conds)
		return NULL;
	c->cond = conds;
	pmm_test_condition *t = &c->cond[c->ncond++];
	*t = (pmm_test_condition){.h_T = NAN, .speed = NAN, .propeller_rate = NAN, .line = p->section_line};
	snprintf(t->name, sizeof t->name, "%s", name);
	return t;
}

static int condition_key(struct parse *p, const char *section, const char *name, const char *value)
{
	char msg[256];
	pmm_test_condition *t = p->cur_cond;
	if (!strcmp(name, "h_T"))
		QTY(PMM_Q_NONE, "", &t->h_T);
	else if (!strcmp(name, "speed"))
		QTY(PMM_Q_SPEED, "m/s", &t->speed);
	else if (!strcmp(name, "propeller_rate"))
		QTY(PMM_Q_REVOLUTIONS, "rps", &t->propeller_rate);
	else if (!strcmp(name, "pool")) {
		if (pmm_cfg_flag(value, &t->pool, msg, sizeof msg))
			return bad_value(p, section, name, value, msg);
	} else if (!strcmp(name, "note"))
		;
	else
		return bad_key(p, section, name, "h_T, speed, propeller_rate, pool, note");
	return 1;
}

static int key_value(struct parse *p, const char *section, const char *name, const char *value)
{
	if (p->new_section || strcmp(section, p->cur_section) != 0) {
		p->new_section = 0;
		snprintf(p->cur_section, sizeof p->cur_section, "%s", section);
		p->cur = NULL;
		p->cur_cond = NULL;
		if (!strncmp(section, "condition ", 10) && !(p->cur_cond = new_condition(p, section + 10)))
			return 0;
		if (!strncmp(section, "run ", 4)) {
			const char *id = section + 4;
			while (*id == ' ')
				id++;
			if (!*id) {
				pmm_error_set(p->err, PMM_EPARSE, p->path, p->line, 0,
					      "a [run] section needs an id: [run ID]");
				p->status = PMM_EPARSE;
				return 0;
			}
			if (!(p->cur = new_run(p, id)))
				return 0;
			p->cur->line = p->section_line;
		}
	}
	if (!strcmp(section, "campaign"))
		return campaign_key(p, section, name, value);
	if (!strcmp(section, "ship"))
		return ship_key(p, section, name, value);
	if (!strcmp(section, "channels"))
		return channel_key(p, section, name, value);
	if (!strcmp(section, "analysis"))
		return analysis_key(p, section, name, value);
	if (!strcmp(section, "logs"))
		return logs_key(p, section, name, value);
	if (!strcmp(section, "gauges"))
		return gauge_key(p, section, name, value);
	if (!strcmp(section, "preprocess"))
		return preprocess_key(p, section, name, value);
	if (!strcmp(section, "uncertainty")) {
		p->status = pmm_unc_spec_set(&p->c->uncertainty, name, value, p->path, p->line, p->err);
		return p->status == PMM_OK;
	}
	if (!strcmp(section, "conditions"))
		return conditions_key(p, section, name, value);
	if (p->cur_cond)
		return condition_key(p, section, name, value);
	if (p->cur)
		return run_key(p, section, name, value);
	pmm_error_set(p->err, PMM_EPARSE, p->path, p->line, 1,
		      "unknown section [%s] (expected [campaign], [ship], [channels], [gauges], [preprocess], [analysis], [logs], [uncertainty], [conditions], [condition NAME] or [run ID])",
		      section);
	p->status = PMM_EPARSE;
	return 0;
}

static int handler(pmm_ini *ini, void *user, const char *section, const char *name,
		   const char *value)
{
	struct parse *p = user;
	p->line = ini->line;
	p->new_section = ini->new_section;
	p->section_line = ini->section_line;
	p->line_text = ini->text;
	p->line_size = ini->text_size;
	key_value(p, section, name, value);
	return p->status;
}

/* ---- the runs CSV ---- */

struct runs_csv {
	struct parse *p;
	char **key;        /* header keys */
	char **unit;       /* header units or NULL */
	size_t ncol;
	long header_line;
};

/* The names a runs-list header may use, for the closest match. */
static const char *const run_columns[] = {
	"id", "file", "mode", "h_T", "speed", "drift", "rudder", "eta", "propeller_rate", "condition", "sway_amplitude",
	"yaw_amplitude", "surge_amplitude", "frequency", "yaw_rate", "radius", "note", "header_line", "skip_lines",
	"header", "units_row", "separator", "decimal", "encoding", "zero_window", "zero", "input",
	"X", "Y", "N", "X'", "Y'", "N'", "sd_X", "sd_Y", "sd_N", "sd_X'", "sd_Y'", "sd_N'", "samples"};

static int unknown_runs_column(struct parse *p, long line, char **field, size_t n, size_t j,
			       const char *key)
{
	char found[200], vis[96];
	pmm_name_list((const char *const *)field, n, 8, found, sizeof found);
	const char *near = pmm_name_closest(key, run_columns, sizeof run_columns / sizeof *run_columns);
	return pmm_error_set(p->err, PMM_EPARSE, p->path, line, (long)j + 1,
			     "unknown column %s, closest known '%s': rename the header field to '%s' "
			     "(a unit goes in brackets: '%s [deg]'); found fields: %s; known: id, %s",
			     pmm_series_text_visible(key, vis, sizeof vis), near, near, near, found, run_keys);
}

/* A runs-list cell written with a decimal comma, as a semicolon-separated
 * spreadsheet export writes numbers ("0,5848", "-16,0013 deg", "1,2e-3"):
 * the comma becomes a point. Only a cell that the number parser reads as
 * one number with its comma between digits (and a unit after a blank) changes,
 * so file names, notes and marks stay as written. */
static void decimal_comma(char *s)
{
	char *comma = strchr(s, ',');
	if (!comma || comma == s || !isdigit((unsigned char)comma[-1]) || !isdigit((unsigned char)comma[1]))
		return;
	double v;
	const char *after = pmm_number_scan_dec(s, s + strlen(s), ',', &v);
	if (after && after > comma && (*after == '\0' || *after == ' '))
		*comma = '.';
}

static int runs_row(void *user, long line, char **field, size_t n)
{
	struct runs_csv *rc = user;
	struct parse *p = rc->p;
	p->line = line;
	if (!rc->key) {  /* the header: "key" or "key [unit]" */
		rc->key = calloc(n, sizeof *rc->key);
		rc->unit = calloc(n, sizeof *rc->unit);
		if (!rc->key || !rc->unit)
			return pmm_error_set(p->err, PMM_ENOMEM, p->path, line, 0, "out of memory");
		rc->ncol = n;
		rc->header_line = line;
		int has_id = 0;
		for (size_t j = 0; j < n; j++) {
			char *b = strchr(field[j], '[');
			if (b) {
				char *e = strchr(b, ']');
				if (!e || e[1])
					return pmm_error_set(p->err, PMM_EPARSE, p->path, line, (long)j + 1,
							     "header '%s': expected 'name' or 'name [unit]'", field[j]);
				*e = '\0';
				rc->unit[j] = strdup(b + 1);
				while (b > field[j] && b[-1] == ' ')
					b--;
				*b = '\0';
			}
			rc->key[j] = strdup(field[j]);
			if (!rc->key[j] || (b && !rc->unit[j]))
				return pmm_error_set(p->err, PMM_ENOMEM, p->path, line, 0, "out of memory");
			has_id |= !strcmp(rc->key[j], "id");
			if (!strcmp(rc->key[j], "file"))
				p->runs_file_column = (long)j + 1;
			pmm_run probe = {0};
			char msg[256];
			if (strcmp(rc->key[j], "id") &&
			    run_set(&probe, "", rc->key[j], "", NULL, msg, sizeof msg) == -2)
				return unknown_runs_column(p, line, field, n, j, rc->key[j]);
			if (pmm_run_table_header(rc->key[j], rc->unit[j], msg, sizeof msg) != 0)
				return pmm_error_set(p->err, PMM_EPARSE, p->path, line, (long)j + 1, "column '%s': %s",
						     rc->key[j], msg);
		}
		if (!has_id)
			return pmm_error_set(p->err, PMM_EDATA, p->path, line, 0,
					     "the runs list needs an 'id' column");
		return PMM_OK;
	}
	if (n != rc->ncol)
		return pmm_error_set(p->err, PMM_EPARSE, p->path, line, (long)(n < rc->ncol ? n : rc->ncol) + 1,
				     "ragged row: %zu fields where the header has %zu", n, rc->ncol);
	const char *id = NULL;
	for (size_t j = 0; j < n; j++)
		if (!strcmp(rc->key[j], "id"))
			id = field[j];
	if (!id || !*id)
		return pmm_error_set(p->err, PMM_EDATA, p->path, line, 0, "empty run id");
	pmm_run *r = new_run(p, id);
	if (!r)
		return p->status;
	for (size_t j = 0; j < n; j++) {
		char msg[256];
		if (!strcmp(rc->key[j], "id") || !strcmp(rc->key[j], "note"))
			continue;
		if (!*field[j] && strcmp(rc->key[j], "mode"))
			continue;  /* an empty cell keeps the default (an empty file: a table row) */
		decimal_comma(field[j]);
		if (run_set(r, p->c->dir, rc->key[j], field[j], rc->unit[j], msg, sizeof msg) != 0)
			return pmm_error_set(p->err, PMM_EPARSE, p->path, line, (long)j + 1, "column '%s': %s",
					     rc->key[j], msg);
		if (pmm_run_table_key(rc->key[j]) && !r->table.line) {
			r->table.line = line;
			r->table.column = (long)j + 1;
		}
	}
	return PMM_OK;
}

static int read_runs_csv(struct parse *p)
{
	char path[2 * PMM_PATH_MAX + 2];
	if (p->runs_file[0] == '/' || !p->c->dir[0])
		snprintf(path, sizeof path, "%s", p->runs_file);
	else
		snprintf(path, sizeof path, "%s/%s", p->c->dir, p->runs_file);
	struct runs_csv rc = {.p = p};
	const char *saved = p->path;
	p->path = path;
	int st = pmm_csv_each_row(path, runs_row, &rc, p->err);
	if (st == PMM_OK && !rc.key)
		st = pmm_error_set(p->err, PMM_EDATA, path, 0, 0, "empty runs list");
	p->path = saved;
	for (size_t j = 0; j < rc.ncol; j++) {
		if (rc.key)
			free(rc.key[j]);
		if (rc.unit)
			free(rc.unit[j]);
	}
	free(rc.key);
	free(rc.unit);
	return st;
}

/* ---- checks and completion ---- */

static int finish_ship(struct parse *p)
{
	struct ship_in *s = &p->ship;
	pmm_ship *ship = &p->c->ship;
	const char *missing = !(s->lpp > 0) ? "lpp" : !(s->beam > 0) ? "beam"
		: !(s->draught > 0) ? "draught" : !(s->mass > 0) ? "mass" : NULL;
	if (missing)
		return pmm_error_set(p->err, PMM_EDATA, p->path, 0, 0,
				     "[ship] needs a positive %s (lpp, beam, draught in m, mass in kg)", missing);
	if (s->has_iz && s->has_kzz)
		return pmm_error_set(p->err, PMM_EDATA, p->path, 0, 0,
				     "[ship] gives both iz and radius_of_gyration: give one");
	ship->lpp = s->lpp;
	ship->beam = s->beam;
	ship->draught = s->draught;
	ship->mass = s->mass;
	ship->xg = s->has_xg ? s->xg : 0.0;
	ship->xg_assumed = !s->has_xg;
	ship->rho = s->rho > 0 ? s->rho : 1000.0;
	ship->scale = s->scale > 0 ? s->scale : 1.0;
	if (s->has_iz) {
		if (!(s->iz > 0))
			return pmm_error_set(p->err, PMM_EDATA, p->path, 0, 0, "[ship] iz must be positive");
		ship->iz = s->iz;
		ship->kzz = 0;
	} else {
		/* Iz about the origin from the radius of gyration about G; the paper
		 * gives no mass distribution, so 0.25 Lpp is assumed when absent. */
		ship->kzz = s->has_kzz ? s->kzz : 0.25 * s->lpp;
		ship->iz_assumed = !s->has_kzz;
		ship->iz = s->mass * (ship->kzz * ship->kzz + ship->xg * ship->xg);
		if (!(ship->iz > 0) || !isfinite(ship->iz))
			return pmm_error_set(p->err, PMM_EDATA, p->path, s->line_mass, 0,
					     "[ship] Iz = mass (k^2 + xG^2) = %g kg*m^2 is not a positive "
					     "finite number", ship->iz);
	}
	if (!ship->name[0])
		snprintf(ship->name, sizeof ship->name, "%s", "model");
	return PMM_OK;
}

/* The nominal yaw rate of a rotating-arm run: the key yaw_rate, or the
 * carriage speed over the arm's radius (r = U / radius, + centre to
 * starboard). Only mode H turns. */
static int run_yaw_rate(struct parse *p, pmm_run *r)
{
	const char *why = NULL;
	if (r->radius != 0 && r->yaw_rate != 0)
		why = "gives both yaw_rate and radius: give one (r = speed / radius)";
	else if (!isfinite(r->radius))
		why = "has a radius that is not a finite length";
	else if (r->radius != 0 && r->speed > 0)
		r->yaw_rate = r->speed / r->radius;
	const pmm_mode_desc *d = pmm_mode_find(r->mode);
	const int arm = d && d->varied == PMM_VARIED_YAW_RATE;
	if (!why && arm && !(r->yaw_rate != 0 && isfinite(r->yaw_rate)))
		why = "needs a nonzero yaw_rate (deg/s) or radius (m): the yaw rate of the turn, or the arm's radius with r = speed / radius";
	else if (!why && d && !arm && r->yaw_rate != 0)
		why = "gives a yaw rate, but only a rotating-arm run (mode H) turns at a constant yaw rate";
	if (why)
		return pmm_error_set(p->err, PMM_EDATA, r->source, r->line, 0, "run '%s' (mode %c, %s) %s",
				     r->id, r->mode, d ? d->name : "?", why);
	return PMM_OK;
}

static int check_run(struct parse *p, const pmm_run *r)
{
	const char *why = NULL;
	int nofile = 0;
	if (!r->mode)
		why = "has no mode (A-H)";
	else if ((nofile = !r->file[0] && !pmm_run_is_table(r)))
		why = "has neither a log (file) nor steady forces (X, Y, N or X', Y', N' of a steady-force "
		      "table): give one";
	else if (!(r->h_T > 1.0))
		why = "needs h_T > 1 (water depth / draught)";
	else if (!(r->speed > 0))
		why = "needs a positive nominal speed";
	else if (pmm_mode_is_dynamic(r->mode) && !(r->omega > 0))
		why = "is dynamic and needs a positive frequency";
	else if (!(r->eta > -10 && r->eta < 10))
		why = "has an implausible eta (|eta| >= 10)";
	else if (r->input != PMM_INPUT_LOG && !pmm_mode_is_dynamic(r->mode))
		why = "is static: input = cycle or fourier is for dynamic runs (C-F)";
	/* a runs-list row without a log points at its empty file cell */
	long col = nofile && strcmp(r->source, p->path) ? p->runs_file_column : 0;
	if (why)
		return pmm_error_set(p->err, PMM_EDATA, r->source, r->line, col, "run '%s' %s", r->id, why);
	return PMM_OK;
}

static void set_dir(pmm_campaign *c, const char *path)
{
	snprintf(c->path, sizeof c->path, "%s", path);
	snprintf(c->dir, sizeof c->dir, "%s", path);
	char *slash = strrchr(c->dir, '/');
	if (slash)
		*slash = '\0';
	else
		c->dir[0] = '\0';
}

int pmm_campaign_read(const char *path, pmm_campaign **out, pmm_error *err)
{
	if (!path || !out)
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "invalid arguments");
	*out = NULL;
	pmm_campaign *c = calloc(1, sizeof *c);
	if (!c)
		return pmm_error_set(err, PMM_ENOMEM, path, 0, 0, "out of memory");
	set_dir(c, path);
	for (int i = 0; i < PMM_CH_COUNT; i++)
		c->channel[i].factor = 1.0;
	pmm_campaign_analysis_default(&c->analysis, 1.0);
	pmm_unc_spec_default(&c->uncertainty);
	pmm_campaign_conditions_default(&c->conditions);
	snprintf(c->uncertainty.path, sizeof c->uncertainty.path, "%s", path);
	struct parse p = {.c = c, .path = path, .err = err, .status = PMM_OK,
			  .analysis_lpp_pending = 1};
	int st = pmm_ini_read(path, "give the campaign file inside it (FOLDER/campaign.ini)", 0,
			      handler, &p, err);
	if (st == PMM_OK && p.runs_file[0])
		st = read_runs_csv(&p);
	if (st == PMM_OK)
		st = finish_ship(&p);
	if (st == PMM_OK && p.analysis_lpp_pending)
		c->analysis.static_sway_tol = 0.005 * c->ship.lpp;
	if (st == PMM_OK && !p.has_inertia_removal)
		c->remove_inertia = c->forces_include_inertia;
	if (st == PMM_OK && c->remove_inertia && !c->forces_include_inertia)
		st = pmm_error_set(err, PMM_EDATA, path, 0, 0,
				   "remove_inertia = yes needs forces_include_inertia = yes");
	if (st == PMM_OK && c->nrun == 0)
		st = pmm_error_set(err, PMM_EDATA, path, 0, 0,
				   "no runs: add [run ID] sections or a runs list ([campaign] runs = FILE)");
	if (st == PMM_OK)
		st = finish_channels(&p);
	if (st == PMM_OK)
		resolve_zero(c, c->pre.zero, sizeof c->pre.zero);
	if (st == PMM_OK)
		st = pmm_campaign_conditions_form(c, err);
	for (size_t i = 0; st == PMM_OK && i < c->nrun; i++) {
		pmm_run *r = &c->run[i];
		merge_logs(&c->logs, r);
		/* the run's zero over the campaign's: a run's zero_window or zero
		 * replaces both */
		if (r->zero_set)
			resolve_zero(c, r->pre.zero, sizeof r->pre.zero);
		else {
			snprintf(r->pre.zero, sizeof r->pre.zero, "%s", c->pre.zero);
			r->pre.zero_t0 = c->pre.zero_t0;
			r->pre.zero_t1 = c->pre.zero_t1;
		}
		memcpy(r->pre.offset, c->pre.offset, sizeof r->pre.offset);
		r->pre.dynamometer_x = c->pre.dynamometer_x;
		r->pre.lowpass = c->pre.lowpass;
		r->pre.decimate = c->pre.decimate;
		st = pmm_run_table_finish(r, err);
		if (st == PMM_OK)
			st = check_run(&p, r);
		if (st == PMM_OK)
			st = run_yaw_rate(&p, r);
	}
	if (st == PMM_OK)
		st = pmm_unc_spec_check(&c->uncertainty, err);
	if (st != PMM_OK) {
		pmm_campaign_free(c);
		return st;
	}
	if (!c->name[0])
		snprintf(c->name, sizeof c->name, "%s", path);
	*out = c;
	return PMM_OK;
}

void pmm_campaign_free(pmm_campaign *c)
{
	if (!c)
		return;
	free(c->run);
	free(c->cond);
	free(c);
}

const pmm_run *pmm_campaign_find_run(const pmm_campaign *c, const char *id)
{
	for (size_t i = 0; c && id && i < c->nrun; i++)
		if (!strcmp(c->run[i].id, id))
			return &c->run[i];
	return NULL;
}
