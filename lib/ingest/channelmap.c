/* Channel resolution: which field of a log's header holds each channel, in
 * which unit, and, when a channel is not there, a message that shows what
 * was found (invisible characters included), which names were tried, the
 * closest field and the [channels] line that would fix it. A lab's header
 * is someone else's: "TIME", "Fy [N]" and a byte-order mark are normal. */
#include "channelmap.h"
#include "namematch.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

/* Default column names: SIMMAN 2014 captive-test files name time, x, y, psi,
 * u, v, r, X, Y, N; common logger names are accepted too. First match wins. */
static const char *const default_names[PMM_CH_COUNT][4] = {
	[PMM_CH_TIME] = {"time", "Time", "t", NULL},
	[PMM_CH_SPEED] = {"U", "speed", "carriage_speed", NULL},
	[PMM_CH_SWAY] = {"y", "y0", "sway", NULL},
	[PMM_CH_SWAY_VEL] = {"ydot", "y0dot", NULL, NULL},
	[PMM_CH_YAW] = {"psi", "yaw", NULL, NULL},
	[PMM_CH_YAW_RATE] = {"r", "psidot", NULL, NULL},
	[PMM_CH_RUDDER] = {"delta", "rudder", NULL, NULL},
	[PMM_CH_PROPELLER] = {"n", "rps", NULL, NULL},
	[PMM_CH_ETA] = {"eta", NULL, NULL, NULL},
	[PMM_CH_X] = {"X", "Fx", NULL, NULL},
	[PMM_CH_Y] = {"Y", "Fy", NULL, NULL},
	[PMM_CH_N] = {"N", "Mz", NULL, NULL},
};

/* snprintf for message text, where truncation of a long header is fine. */
static void textf(char *buf, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void textf(char *buf, size_t size, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, size, fmt, ap);
	va_end(ap);
}

/* The names tried for channel id: the mapped column, or the defaults. */
static size_t tried_names(const pmm_campaign *c, int id, const char **out)
{
	if (c->channel[id].mapped) {
		out[0] = c->channel[id].column;
		return 1;
	}
	size_t n = 0;
	for (int k = 0; k < 4 && default_names[id][k]; k++)
		out[n++] = default_names[id][k];
	return n;
}

/* Whether a header field is exactly a default name of another channel: then
 * a match ignoring case would take another channel's column (y and Y). */
static int claimed_exactly(const char *field_name, int id)
{
	for (int o = 0; o < PMM_CH_COUNT; o++)
		for (int k = 0; o != id && k < 4 && default_names[o][k]; k++)
			if (!strcmp(default_names[o][k], field_name))
				return 1;
	return 0;
}

/* The field of h that a name matches: pass 0 exact (the whole field or its
 * name part), pass 1 ignoring case. -1 if none. */
static int find_field(const pmm_series_header_info *h, const char *want, int pass, int id)
{
	long num = pmm_series_column_number(want);
	if (num > 0)
		return pass == 0 && (size_t)num <= h->nfield ? (int)num - 1 : -1;
	for (size_t f = 0; f < h->nfield; f++) {
		char name[PMM_NAME_MAX], unit[32];
		pmm_series_header_split(h->name[f], name, sizeof name, unit, sizeof unit);
		if (pass == 0 && (!strcmp(h->name[f], want) || !strcmp(name, want)))
			return (int)f;
		if (pass == 1 && strlen(want) >= 2 && !claimed_exactly(name, id) &&
		    (!strcasecmp(h->name[f], want) || !strcasecmp(name, want)))
			return (int)f;
	}
	return -1;
}

static void add_note(pmm_channel_set *set, const char *fmt, const char *a, const char *b,
		     const char *d)
{
	size_t k = strlen(set->note);
	if (k + 1 >= sizeof set->note)
		return;
	if (k)
		k += (size_t)snprintf(set->note + k, sizeof set->note - k, "; ");
	if (k < sizeof set->note)
		textf(set->note + k, sizeof set->note - k, fmt, a, b, d);
}

/* A column reference as a [channels] value: quoted when it holds blanks. */
static void column_ref(const char *field, char *buf, size_t size)
{
	int odd = 0;
	for (const unsigned char *p = (const unsigned char *)field; *p; p++)
		odd |= *p == ' ' || *p == '\t' || *p >= 0x80;
	if (odd)
		textf(buf, size, "\"%s\"", field);
	else
		textf(buf, size, "%s", field);
}

/* The unit of field f: from the header ("Fy [N]") or the units row. */
static const char *field_unit(const pmm_series_header_info *h, int f, char *buf, size_t size,
			      const char **from)
{
	char name[PMM_NAME_MAX];
	if (pmm_series_header_split(h->name[f], name, sizeof name, buf, size) && buf[0]) {
		*from = "header";
		return buf;
	}
	if (h->unit && h->unit[f][0]) {
		*from = "units row";
		return h->unit[f];
	}
	return NULL;
}

static int set_problem(pmm_channel_set *set, int id, int code, const char *text)
{
	pmm_channel_use *u = &set->ch[id];
	if (!u->problem) {
		u->problem = code;
		textf(u->why, sizeof u->why, "%s", text);
		set->nproblem++;
	}
	return code;
}

/* The units of a found channel: the map's, the header's, or SI. */
static void resolve_unit(const pmm_campaign *c, const pmm_run *r, const pmm_series_header_info *h,
			 int id, pmm_channel_set *set)
{
	const pmm_channel *ch = &c->channel[id];
	pmm_channel_use *u = &set->ch[id];
	pmm_dimension q = pmm_campaign_channel_quantity(id);
	char hb[64], msg[PMM_ERROR_TEXT_MAX], list[160], vis[96];
	const char *from = NULL;
	const char *hu = field_unit(h, u->field, hb, sizeof hb, &from);
	double hf = 0;
	int hknown = hu && pmm_units_factor(q, hu, &hf) == PMM_OK;
	double user = 1.0;  /* the map's factor beyond its unit */
	if (ch->mapped) {
		double mf = 1.0;
		pmm_units_factor(q, ch->unit, &mf);
		user = ch->factor / mf;
	}
	if (ch->mapped && ch->unit_given) {
		u->factor = ch->factor;
		textf(u->unit, sizeof u->unit, "%s", ch->unit);
		u->unit_from = "map";
		double mf = 1.0;
		pmm_units_factor(q, ch->unit, &mf);
		if (hknown && fabs(hf - mf) > 1e-12 * fabs(mf)) {
			textf(msg, sizeof msg,
				 "run '%s': channel '%s' is mapped in %s (%s line %ld) but its column %s says "
				 "%s (%s): the two contradict each other; correct the map or the header",
				 r->id, pmm_campaign_channel_key(id), ch->unit, c->path, ch->line,
				 pmm_series_text_visible(h->name[u->field], vis, sizeof vis), hu, from);
			set_problem(set, id, PMM_EDATA, msg);
		}
		return;
	}
	if (!hu) {
		u->factor = ch->mapped ? ch->factor : 1.0;
		textf(u->unit, sizeof u->unit, "%s", pmm_units_si(q));
		u->unit_from = "SI (default)";
		return;
	}
	if (!hknown) {
		char ref[PMM_NAME_MAX + 2];
		column_ref(h->name[u->field], ref, sizeof ref);
		textf(msg, sizeof msg,
			 "run '%s': the unit '%s' of column %s (%s) is not a %s unit (known: %s); give the "
			 "unit in [channels], e.g. %s = %s %s FACTOR",
			 r->id, hu, pmm_series_text_visible(h->name[u->field], vis, sizeof vis), from,
			 pmm_units_dimension_name(q), pmm_units_list(q, list, sizeof list), pmm_campaign_channel_key(id), ref,
			 pmm_units_si(q));
		set_problem(set, id, PMM_EDATA, msg);
		return;
	}
	u->factor = hf * user;
	textf(u->unit, sizeof u->unit, "%s", hu);
	u->unit_from = from;
}

/* The gauges of the derived channels: each by its column (exact, then
 * ignoring case), in the unit [gauges] gives, which a header unit must not
 * contradict. A derived channel resolves when all its gauges do. */
static void resolve_derived(const pmm_campaign *c, const pmm_run *r, const pmm_series_header_info *h,
			    pmm_channel_set *set)
{
	char msg[PMM_ERROR_TEXT_MAX], vis[96], found[220];
	for (int id = 0; id < PMM_CH_COUNT; id++) {
		const pmm_channel *ch = &c->channel[id];
		pmm_channel_use *u = &set->ch[id];
		if (ch->nterm <= 0)
			continue;
		int ok = 1;
		for (int k = 0; k < ch->nterm; k++) {
			int gi = ch->term[k];
			const pmm_gauge *g = &c->gauge[gi];
			pmm_channel_use *gu = &set->gauge[gi];
			if (gu->field < 0 && !gu->problem) {
				gu->field = find_field(h, g->column, 0, -1);
				if (gu->field < 0 && (gu->field = find_field(h, g->column, 1, -1)) >= 0)
					add_note(set, "gauge '%s' taken from column %s (the name '%s' matched ignoring case)",
						 g->name, pmm_series_text_visible(h->name[gu->field], vis, sizeof vis), g->column);
			}
			if (gu->field < 0) {
				pmm_name_list((const char *const *)h->name, h->nfield, 10, found, sizeof found);
				const char *best = pmm_name_closest(g->column, (const char *const *)h->name, h->nfield);
				textf(msg, sizeof msg,
				      "missing channel: run '%s': %s = %s needs gauge '%s', column '%s' (%s line %ld), "
				      "which the log lacks; closest: %s; fix the [gauges] line: %s = %s %s; fields: %s",
				      r->id, pmm_campaign_channel_key(id), ch->expr, g->name, g->column, c->path, g->line,
				      best ? pmm_series_text_visible(best, vis, sizeof vis) : "(none)", g->name,
				      best ? best : "COLUMN", g->unit, found);
				set_problem(set, id, PMM_ENOTFOUND, msg);
				ok = 0;
				continue;
			}
			textf(gu->column, sizeof gu->column, "%s", h->name[gu->field]);
			textf(gu->unit, sizeof gu->unit, "%s", g->unit);
			gu->unit_from = "map";
			gu->factor = g->factor;
			gu->mapped = 1;
			char hb[64];
			const char *from = NULL;
			const char *hu = field_unit(h, gu->field, hb, sizeof hb, &from);
			double hf, gf = 1.0;
			pmm_units_factor(g->q, g->unit, &gf);
			if (hu && pmm_units_factor(g->q, hu, &hf) == PMM_OK && fabs(hf - gf) > 1e-12 * gf) {
				textf(msg, sizeof msg,
				      "run '%s': gauge '%s' is given in %s (%s line %ld) but its column %s says %s "
				      "(%s): the two contradict each other; correct the [gauges] line or the header",
				      r->id, g->name, g->unit, c->path, g->line,
				      pmm_series_text_visible(h->name[gu->field], vis, sizeof vis), hu, from);
				set_problem(set, id, PMM_EDATA, msg);
				ok = 0;
			}
		}
		u->derived = ok;
		textf(u->column, sizeof u->column, "%s", ch->expr);
		textf(u->unit, sizeof u->unit, "%s", pmm_units_si(pmm_campaign_channel_quantity(id)));
		u->unit_from = "gauges";
		u->factor = 1.0;
	}
}

/* The message of an absent channel (id, or alt when alt >= 0). */
static void absent_message(const pmm_campaign *c, const pmm_run *r, const pmm_series_header_info *h,
			   const pmm_channel_set *set, int id, int alt, const char *why, char *msg, size_t size)
{
	const char *tried[8];
	size_t nt = tried_names(c, id, tried);
	if (alt >= 0)
		nt += tried_names(c, alt, tried + nt);
	char tl[160] = "", found[220], fix[200], vis[96], bv[96];
	size_t k = 0;
	for (size_t i = 0; i < nt && k < sizeof tl; i++)
		k += (size_t)snprintf(tl + k, sizeof tl - k, "%s%s", i ? ", " : "", tried[i]);
	pmm_name_list((const char *const *)h->name, h->nfield, 10, found, sizeof found);
	/* the closest field to any of the tried names, by its name part:
	 * fields no other channel took first, case differences breaking ties */
	const char *best = NULL;
	size_t bd = (size_t)-1;
	for (size_t f = 0; f < h->nfield; f++) {
		char name[PMM_NAME_MAX], unit[32];
		pmm_series_header_split(h->name[f], name, sizeof name, unit, sizeof unit);
		int taken = 0;
		for (int o = 0; o < PMM_CH_COUNT; o++)
			taken |= set->ch[o].field == (int)f;
		for (size_t i = 0; i < nt; i++) {
			size_t d = pmm_name_distance(name, tried[i]);
			if (d == (size_t)-1)
				continue;
			d = 4 * d + (strcmp(name, tried[i]) != 0) + (taken ? 1000 : 0);
			if (d < bd) {
				bd = d;
				best = h->name[f];
			}
		}
	}
	const pmm_channel *ch = &c->channel[id];
	const char *unit = ch->mapped && ch->unit_given ? ch->unit : pmm_units_si(pmm_campaign_channel_quantity(id));
	char ref[PMM_NAME_MAX + 2];
	if (best)
		column_ref(best, ref, sizeof ref);
	else
		textf(ref, sizeof ref, "COLUMN");
	textf(fix, sizeof fix, "%s = %s %s", pmm_campaign_channel_key(id), ref, unit);
	char head[48];
	if (h->line > 0)
		textf(head, sizeof head, "header (line %ld)", h->line);
	else
		textf(head, sizeof head, "the file (no header row)");
	char what[96];
	if (alt >= 0)
		textf(what, sizeof what, "'%s' or '%s'", pmm_campaign_channel_key(id), pmm_campaign_channel_key(alt));
	else
		textf(what, sizeof what, "'%s'", pmm_campaign_channel_key(id));
	if (ch->mapped)
		textf(msg, size,
			 "missing channel: run '%s' (%s) needs %s (%s): no column %s, as mapped in %s line "
			 "%ld; closest: %s; fix the [channels] line: %s; %s has fields: %s",
			 r->id, pmm_mode_name(r->mode), what, why, pmm_series_text_visible(ch->column, vis, sizeof vis),
			 c->path, ch->line, best ? pmm_series_text_visible(best, bv, sizeof bv) : "(none)", fix, head,
			 found);
	else
		textf(msg, size,
			 "missing channel: run '%s' (%s) needs %s (%s); names tried: %s (defaults; no "
			 "[channels] line); closest: %s; add to [channels]: %s; %s has fields: %s",
			 r->id, pmm_mode_name(r->mode), what, why, tl,
			 best ? pmm_series_text_visible(best, bv, sizeof bv) : "(none)", fix, head, found);
}

/* The channels a mode needs, as (channel, alternative, why, motion): every
 * mode the time and the forces, a mode whose motion (pmm/mode.h) has one of
 * the motion bits that motion's channel. */
static const struct need {
	int id, alt;
	const char *why;
	unsigned motion;  /* 0: every mode */
} needs[] = {
	{PMM_CH_TIME, -1, "the time stamps", 0},
	{PMM_CH_X, -1, "the surge force", 0},
	{PMM_CH_Y, -1, "the sway force", 0},
	{PMM_CH_N, -1, "the yaw moment", 0},
	{PMM_CH_SWAY, PMM_CH_SWAY_VEL, "the sway motion", PMM_MOTION_SWAY},
	{PMM_CH_YAW, PMM_CH_YAW_RATE, "the yaw motion", PMM_MOTION_YAW},
	{PMM_CH_SPEED, -1, "the surge motion", PMM_MOTION_SURGE},
};

int pmm_channels_resolve(const pmm_campaign *c, const pmm_run *r, const pmm_series_header_info *h,
			 pmm_channel_set *set, pmm_error *err)
{
	memset(set, 0, sizeof *set);
	for (int g = 0; g < PMM_GAUGE_MAX; g++)
		set->gauge[g].field = -1;
	char msg[PMM_ERROR_TEXT_MAX], vis[96];
	for (int id = 0; id < PMM_CH_COUNT; id++) {
		pmm_channel_use *u = &set->ch[id];
		u->field = -1;
		u->mapped = c->channel[id].mapped;
		if (c->channel[id].nterm > 0)
			continue;  /* derived: resolve_derived */
		const char *tried[4];
		size_t nt = tried_names(c, id, tried);
		for (int pass = 0; pass < 2 && u->field < 0; pass++)
			for (size_t i = 0; i < nt && u->field < 0; i++)
				if ((u->field = find_field(h, tried[i], pass, id)) >= 0 && pass == 1) {
					u->ignored_case = 1;
					add_note(set, "channel '%s' taken from column %s (the name '%s' matched "
						 "ignoring case)", pmm_campaign_channel_key(id),
						 pmm_series_text_visible(h->name[u->field], vis, sizeof vis), tried[i]);
				}
		if (u->field < 0)
			continue;
		textf(u->column, sizeof u->column, "%s", h->name[u->field]);
		resolve_unit(c, r, h, id, set);
	}
	resolve_derived(c, r, h, set);
	for (size_t k = 0; k < sizeof needs / sizeof needs[0]; k++) {
		const struct need *nd = &needs[k];
		if (nd->motion && !(pmm_mode_motion(r->mode) & nd->motion))
			continue;
		if (set->ch[nd->id].field >= 0 || set->ch[nd->id].derived ||
		    (nd->alt >= 0 && set->ch[nd->alt].field >= 0))
			continue;
		absent_message(c, r, h, set, nd->id, nd->alt, nd->why, msg, sizeof msg);
		set_problem(set, nd->id, PMM_ENOTFOUND, msg);
	}
	/* a mapped channel that is absent is an error even when the mode does
	 * not need it: the map says the log has it */
	for (int id = 0; id < PMM_CH_COUNT; id++)
		if (c->channel[id].mapped && set->ch[id].field < 0 && !set->ch[id].derived &&
		    !set->ch[id].problem) {
			absent_message(c, r, h, set, id, -1, "mapped in [channels]", msg, sizeof msg);
			set_problem(set, id, PMM_ENOTFOUND, msg);
		}
	for (int id = 0; id < PMM_CH_COUNT; id++)
		if (set->ch[id].problem)
			return pmm_error_set(err, set->ch[id].problem, r->file, h->line, 0, "%s",
					     set->ch[id].why);
	return PMM_OK;
}
