/* The dry run of a campaign (`pmm check`): every run's header is read, its
 * channels resolved with the analysis's own rules (lib/channelmap.c), its
 * columns read with the analysis's own reader (lib/runread.h), and its time
 * base measured. A problem of one run is recorded and the next run checked,
 * so that an engineer sees every problem of a delivery in one pass. */
#include <pmm/check.h>

#include "channelmap.h"
#include "analysis_read.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int add_msg(char ***list, size_t *n, const char *text)
{
	char **l = realloc(*list, (*n + 1) * sizeof *l);
	if (!l)
		return PMM_ENOMEM;
	*list = l;
	if (!(l[*n] = strdup(text)))
		return PMM_ENOMEM;
	(*n)++;
	return PMM_OK;
}

/* "file:line: text" of an error record, as the CLI would print it. */
static int add_error(pmm_check_run *cr, const pmm_error *e)
{
	char buf[PMM_ERROR_TEXT_MAX + PMM_ERROR_PATH_MAX + 48];
	pmm_error_format(e, buf, sizeof buf);
	if (cr->status == PMM_OK)
		cr->status = e->code;
	return add_msg(&cr->problem, &cr->nproblem, buf);
}

static int add_warning(pmm_check_run *cr, const char *text)
{
	return add_msg(&cr->warning, &cr->nwarning, text);
}

/* Rate, regularity, duration and cycles from the time column; the time
 * problems the analysis would refuse. */
static int sampling(const pmm_campaign *c, const pmm_run *r, pmm_check_run *cr, const pmm_series *s,
		    const double *t)
{
	pmm_error e = {0};
	pmm_error_clear(&e);
	cr->nrow = s->nrow;
	if (s->nrow == 0)
		return PMM_OK;
	cr->t_start = t[0];
	cr->duration = t[s->nrow - 1] - t[0];
	if (pmm_mode_is_dynamic(r->mode))
		cr->cycles = cr->duration * r->omega / (2 * M_PI);
	double med = NAN;
	cr->rate = NAN;
	int st = pmm_run_check_time(c, r, s, t, &cr->jitter, &med, &e);
	if (st == PMM_ENOMEM)
		return st;
	if (st != PMM_OK)
		return add_error(cr, &e);
	cr->rate = med > 0 ? 1.0 / med : NAN;
	char w[256];
	if (cr->jitter > 0.01) {
		snprintf(w, sizeof w, "irregular sampling: steps differ from the median %.6g s by up to %.3g %% "
			 "(flagged 'irregular' above 1 %%)", med, 100 * cr->jitter);
		if (add_warning(cr, w))
			return PMM_ENOMEM;
	}
	double need = c->analysis.skip_periods + 2;
	if (pmm_mode_is_dynamic(r->mode) && r->input == PMM_INPUT_LOG && cr->cycles < need) {
		snprintf(w, sizeof w, "%.3g motion cycles at the nominal %.4g rad/s: the analysis skips %g and "
			 "flags fewer than 2 analysed ('short')", cr->cycles, r->omega, c->analysis.skip_periods);
		if (add_warning(cr, w))
			return PMM_ENOMEM;
	}
	return PMM_OK;
}

/* Reads only the time column (when other channels failed to resolve). */
static int time_only(const pmm_campaign *c, const pmm_run *r, pmm_check_run *cr)
{
	const char *name = cr->ch[PMM_CH_TIME].column;
	pmm_series *s = NULL;
	pmm_error e = {0};
	int st = pmm_series_read_fmt(r->file, &r->logs, &name, 1, &s, &e);
	if (st == PMM_ENOMEM)
		return st;
	if (st != PMM_OK)
		return add_error(cr, &e);
	for (size_t i = 0; i < s->nrow; i++)
		s->col[0][i] *= cr->ch[PMM_CH_TIME].factor;
	st = sampling(c, r, cr, s, s->col[0]);
	pmm_series_free(s);
	return st;
}

/* A table of Fourier coefficients: its rows are the channels. */
static int check_fourier(const pmm_campaign *c, const pmm_run *r, pmm_check_run *cr)
{
	pmm_series *s = NULL;
	struct columns cols;
	pmm_error e = {0};
	int st = pmm_run_read_channels(c, r, &s, &cols, cr->note, sizeof cr->note, &e);
	if (st == PMM_ENOMEM)
		return st;
	if (st != PMM_OK) {
		cr->unresolved = st == PMM_ENOTFOUND;
		return add_error(cr, &e);
	}
	for (int id = 0; id < PMM_CH_COUNT; id++)
		if (cols.idx[id] >= 0 && id != PMM_CH_TIME) {
			pmm_check_channel *ch = &cr->ch[id];
			ch->derived = 1;  /* built, not read from a column */
			ch->found_by = "table";
			snprintf(ch->column, sizeof ch->column, "row '%s'", pmm_campaign_channel_key(id));
			snprintf(ch->unit, sizeof ch->unit, "%s", pmm_units_si(pmm_campaign_channel_quantity(id)));
			ch->unit_from = "table (in SI)";
			ch->factor = 1.0;
		}
	st = add_warning(cr, "input = fourier: one cycle of 360 samples built from the coefficients; no "
			     "transient check, no repeat scatter, no sampling of the original log");
	if (st == PMM_OK)
		st = sampling(c, r, cr, s, s->col[cols.idx[PMM_CH_TIME]]);
	pmm_series_free(s);
	return st;
}

/* A steady run given by its means in a steady-force table: X, Y, N come
 * from the runs list, in SI (or primed); there is no log to read. */
static int check_table(const pmm_run *r, pmm_check_run *cr)
{
	static const int id[3] = {PMM_CH_X, PMM_CH_Y, PMM_CH_N};
	const pmm_run_table *t = &r->table;
	for (int k = 0; k < 3; k++) {
		pmm_check_channel *ch = &cr->ch[id[k]];
		const int primed = (t->primed >> k) & 1;
		ch->derived = 1;  /* given, not read from a column */
		ch->found_by = "table";
		snprintf(ch->column, sizeof ch->column, "%s%s, line %ld", pmm_campaign_channel_key(id[k]), primed ? "'" : "",
			 t->line);
		snprintf(ch->unit, sizeof ch->unit, "%s", primed ? "-" : pmm_units_si(pmm_campaign_channel_quantity(id[k])));
		ch->unit_from = primed ? "table (prime system)" : "table (in SI)";
		ch->factor = 1.0;
	}
	char w[200];
	snprintf(w, sizeof w, "steady-force table: the means are given (%s%s), no log: no sampling, trend or "
		 "window check", t->sd_given ? "with sd" : "no sd", t->samples > 0 ? ", samples" : "");
	return add_warning(cr, w);
}

/* The analysis itself on the channels read: what contradicts the mode is a
 * problem, a quality flag (a spike, a dead channel...) a warning. */
static int verdict(const pmm_campaign *c, const pmm_run *r, pmm_check_run *cr, pmm_series *s,
		   const struct columns *cols)
{
	pmm_run_result *res = malloc(sizeof *res);
	if (!res)
		return PMM_ENOMEM;
	pmm_error e = {0};
	pmm_error_clear(&e);
	int st = pmm_run_analyse_read(c, r, s, cols, res, &e);
	if (st == PMM_ENOMEM) {
		free(res);
		return st;
	}
	if (st != PMM_OK) {
		free(res);
		return add_error(cr, &e);
	}
	cr->analysed = 1;
	cr->flags = res->flags;
	snprintf(cr->quality, sizeof cr->quality, "%s", res->quality);
	st = PMM_OK;
	if (res->flags) {
		char w[1024], names[160];
		snprintf(w, sizeof w, "flagged '%s' by the analysis%s%s",
			 pmm_analysis_flags_text(res->flags, names, sizeof names), res->quality[0] ? ": " : "", res->quality);
		st = add_warning(cr, w);
	}
	free(res);
	return st;
}

static int check_run(const pmm_campaign *c, const pmm_run *r, pmm_check_run *cr)
{
	cr->run = r;
	pmm_error e = {0};
	pmm_error_clear(&e);
	if (pmm_run_is_table(r))
		return check_table(r, cr);
	if (r->input == PMM_INPUT_FOURIER)
		return check_fourier(c, r, cr);
	pmm_series_header_info h;
	int st = pmm_series_header_fmt(r->file, &r->logs, &h, &e);
	if (st == PMM_ENOMEM)
		return st;
	if (st != PMM_OK)
		return add_error(cr, &e);
	cr->header_line = h.line;
	cr->delimiter = h.delimiter;
	cr->bom = h.bom;
	pmm_channel_set *set = malloc(sizeof *set);
	if (!set) {
		pmm_series_header_info_free(&h);
		return PMM_ENOMEM;
	}
	pmm_channels_resolve(c, r, &h, set, &e);
	pmm_series_header_info_free(&h);
	for (int id = 0; id < PMM_CH_COUNT && st == PMM_OK; id++) {
		const pmm_channel_use *u = &set->ch[id];
		pmm_check_channel *ch = &cr->ch[id];
		ch->field = u->field + 1;
		ch->mapped = u->mapped;
		ch->derived = u->derived;
		ch->found_by = u->derived ? "gauges" : u->mapped ? "map" : "default name";
		if (u->field >= 0 || u->derived) {
			snprintf(ch->column, sizeof ch->column, "%s", u->column);
			snprintf(ch->unit, sizeof ch->unit, "%s", u->unit);
			ch->unit_from = u->unit_from;
			ch->factor = u->factor;
		}
		if (u->problem) {
			pmm_error pe = {0};
			pmm_error_set(&pe, u->problem, r->file, cr->header_line, 0, "%s", u->why);
			st = add_error(cr, &pe);
			cr->unresolved = 1;
		}
	}
	if (st == PMM_OK && set->note[0])
		st = add_warning(cr, set->note);
	int time_ok = set->ch[PMM_CH_TIME].field >= 0 && !set->ch[PMM_CH_TIME].problem;
	int all_ok = set->nproblem == 0;
	size_t resolve_note = strlen(set->note);
	free(set);
	if (st != PMM_OK)
		return st;
	if (all_ok) {
		pmm_series *s = NULL;
		struct columns cols;
		st = pmm_run_read_channels(c, r, &s, &cols, cr->note, sizeof cr->note, &e);
		if (st == PMM_ENOMEM)
			return st;
		if (st != PMM_OK)
			return add_error(cr, &e);
		/* the resolution's notes are warnings already: keep the preprocessing's */
		size_t skip = resolve_note + (cr->note[resolve_note] ? 2 : 0);
		if (resolve_note && skip <= strlen(cr->note))
			memmove(cr->note, cr->note + skip, strlen(cr->note + skip) + 1);
		st = sampling(c, r, cr, s, s->col[cols.idx[PMM_CH_TIME]]);
		if (st == PMM_OK && cr->nproblem == 0)
			st = verdict(c, r, cr, s, &cols);
		pmm_series_free(s);
		return st;
	}
	return time_ok ? time_only(c, r, cr) : PMM_OK;
}

int pmm_check_campaign(const pmm_campaign *c, pmm_check_report **out, pmm_error *err)
{
	if (!c || !out)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	*out = NULL;
	pmm_check_report *rep = calloc(1, sizeof *rep);
	if (!rep || !(rep->run = calloc(c->nrun ? c->nrun : 1, sizeof *rep->run))) {
		free(rep);
		return pmm_error_set(err, PMM_ENOMEM, c->path, 0, 0, "out of memory");
	}
	rep->nrun = c->nrun;
	for (size_t i = 0; i < c->nrun; i++) {
		pmm_check_run *cr = &rep->run[i];
		if (check_run(c, &c->run[i], cr) != PMM_OK) {
			pmm_check_report_free(rep);
			return pmm_error_set(err, PMM_ENOMEM, c->path, 0, 0, "out of memory");
		}
		rep->nproblem += cr->nproblem;
		rep->nwarning += cr->nwarning;
		rep->nunresolved += cr->unresolved != 0;
	}
	*out = rep;
	return PMM_OK;
}

void pmm_check_report_free(pmm_check_report *r)
{
	if (!r)
		return;
	for (size_t i = 0; i < r->nrun; i++) {
		pmm_check_run *cr = &r->run[i];
		for (size_t k = 0; k < cr->nproblem; k++)
			free(cr->problem[k]);
		for (size_t k = 0; k < cr->nwarning; k++)
			free(cr->warning[k]);
		free(cr->problem);
		free(cr->warning);
	}
	free(r->run);
	free(r);
}
