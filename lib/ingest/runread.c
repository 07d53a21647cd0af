/* Reading one run's channels: the header, the channel resolution
 * (lib/channelmap.c), the columns found read once each and converted to SI,
 * the derived channels summed from their gauges, then the preprocessing
 * (lib/preprocess.c). The analysis and `pmm check` read runs through here,
 * so that the dry run sees exactly what the analysis will. */
#include "runread.h"

#include "channelmap.h"
#include "csvtext.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct wanted {
	const char *name[PMM_CH_COUNT + PMM_GAUGE_MAX];
	int field[PMM_CH_COUNT + PMM_GAUGE_MAX];
	double factor[PMM_CH_COUNT + PMM_GAUGE_MAX];
	size_t n;
};

/* The series index of header field f read with factor; -1 when the field
 * is already read with another factor (two units for one column). */
static int want_field(struct wanted *w, const pmm_series_header_info *h, int f, double factor)
{
	for (size_t k = 0; k < w->n; k++)
		if (w->field[k] == f)
			return w->factor[k] == factor ? (int)k : -1;
	w->field[w->n] = f;
	w->name[w->n] = h->name[f];
	w->factor[w->n] = factor;
	return (int)w->n++;
}

/* Appends column x (owned by s from now on) named name to s. */
static int append_column(pmm_series *s, double *x, const char *name)
{
	double **col = realloc(s->col, (s->ncol + 1) * sizeof *col);
	if (!col)
		return PMM_ENOMEM;
	s->col = col;
	char **nm = realloc(s->name, (s->ncol + 1) * sizeof *nm);
	if (!nm)
		return PMM_ENOMEM;
	s->name = nm;
	if (!(nm[s->ncol] = strdup(name)))
		return PMM_ENOMEM;
	col[s->ncol++] = x;
	return PMM_OK;
}

/* ---- a run given as Fourier coefficients (input = fourier) ---- */

/* Samples of the one cycle built from the coefficients: enough for the
 * highest harmonic (8) many times over; uniform over [0, T) so that the
 * least-squares fit returns the coefficients exactly. */
#define FOURIER_SAMPLES 360

struct fourier_table {
	const pmm_run *r;
	pmm_error *err;
	int have_header;
	int ncoef;                          /* harmonic pairs in the table */
	int seen[PMM_CH_COUNT];
	double c[PMM_CH_COUNT][2 * 8 + 1];  /* c0, a1, b1, a2, b2, ... in SI */
};

static int fourier_row(void *user, long line, char **field, size_t n)
{
	struct fourier_table *ft = user;
	const pmm_run *r = ft->r;
	if (!ft->have_header) {
		ft->have_header = 1;
		static const char *const want[] = {"channel", "unit", "c0", "a1", "b1", "a2", "b2", "a3", "b3",
						   "a4", "b4", "a5", "b5", "a6", "b6", "a7", "b7", "a8", "b8"};
		if (n < 5 || (n - 3) % 2 || n > sizeof want / sizeof *want)
			return pmm_error_set(ft->err, PMM_EPARSE, r->file, line, 0,
					     "a Fourier-coefficient table's header is channel,unit,c0,a1,b1[,a2,b2 ...] "
					     "(at most 8 harmonics); found %zu fields", n);
		for (size_t j = 0; j < n; j++)
			if (strcmp(field[j], want[j]))
				return pmm_error_set(ft->err, PMM_EPARSE, r->file, line, (long)j + 1,
						     "header field %zu is '%s', expected '%s' "
						     "(channel,unit,c0,a1,b1,a2,b2 ...)", j + 1, field[j], want[j]);
		ft->ncoef = (int)(n - 3) / 2;
		return PMM_OK;
	}
	if (n != (size_t)(3 + 2 * ft->ncoef))
		return pmm_error_set(ft->err, PMM_EPARSE, r->file, line, 0,
				     "ragged row: %zu fields where the header has %d", n, 3 + 2 * ft->ncoef);
	int id = -1;
	for (int k = 0; k < PMM_CH_COUNT; k++)
		if (!strcmp(field[0], pmm_campaign_channel_key(k)))
			id = k;
	if (id < 0 || id == PMM_CH_TIME)
		return pmm_error_set(ft->err, PMM_EPARSE, r->file, line, 1,
				     "'%s' is not a channel (speed, sway, sway_velocity, yaw, yaw_rate, rudder, "
				     "propeller, eta, X, Y, N)", field[0]);
	if (ft->seen[id])
		return pmm_error_set(ft->err, PMM_EDATA, r->file, line, 1, "channel '%s' given twice", field[0]);
	double f;
	pmm_dimension q = pmm_campaign_channel_quantity(id);
	if (pmm_units_factor(q, field[1], &f) != PMM_OK) {
		char list[160];
		return pmm_error_set(ft->err, PMM_EPARSE, r->file, line, 2, "unknown %s unit '%s' (known: %s)",
				     pmm_units_dimension_name(q), field[1], pmm_units_list(q, list, sizeof list));
	}
	for (size_t j = 2; j < n; j++) {
		double v;
		if (pmm_number_parse(field[j], strlen(field[j]), &v) != 0)
			return pmm_error_set(ft->err, PMM_EPARSE, r->file, line, (long)j + 1,
					     "expected a finite decimal number, found '%s'", field[j]);
		ft->c[id][j - 2] = v * f;
	}
	ft->seen[id] = 1;
	return PMM_OK;
}

/* One cycle of samples of every channel of the table, t in [0, T). */
static int read_fourier(const pmm_run *r, pmm_series **out, struct columns *cols, pmm_error *err)
{
	struct fourier_table *ft = calloc(1, sizeof *ft);
	if (!ft)
		return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	ft->r = r;
	ft->err = err;
	int st = pmm_csv_each_row(r->file, fourier_row, ft, err);
	if (st == PMM_OK && !ft->have_header)
		st = pmm_error_set(err, PMM_EDATA, r->file, 0, 0, "empty Fourier-coefficient table");
	/* the channels the mode needs, as pmm_channels_resolve asks of a log */
	static const struct {
		int id, alt;
		unsigned motion;  /* pmm/mode.h; 0: every (dynamic) mode */
	} need[] = {{PMM_CH_X, -1, 0}, {PMM_CH_Y, -1, 0}, {PMM_CH_N, -1, 0},
		    {PMM_CH_SWAY, PMM_CH_SWAY_VEL, PMM_MOTION_SWAY}, {PMM_CH_YAW, PMM_CH_YAW_RATE, PMM_MOTION_YAW},
		    {PMM_CH_SPEED, -1, PMM_MOTION_SURGE}};
	const unsigned motion = pmm_mode_motion(r->mode);
	for (size_t k = 0; st == PMM_OK && k < sizeof need / sizeof *need; k++)
		if (pmm_mode_is_dynamic(r->mode) && (!need[k].motion || (motion & need[k].motion)) &&
		    !ft->seen[need[k].id] &&
		    !(need[k].alt >= 0 && ft->seen[need[k].alt]))
			st = pmm_error_set(err, PMM_ENOTFOUND, r->file, 0, 0,
					   "missing channel: run '%s' (%s) needs '%s'%s%s%s: add its row to the "
					   "table (%s,UNIT,c0,a1,b1,...)", r->id, pmm_mode_name(r->mode),
					   pmm_campaign_channel_key(need[k].id), need[k].alt >= 0 ? " or '" : "",
					   need[k].alt >= 0 ? pmm_campaign_channel_key(need[k].alt) : "",
					   need[k].alt >= 0 ? "'" : "", pmm_campaign_channel_key(need[k].id));
	pmm_series *s = NULL;
	if (st == PMM_OK && !(s = calloc(1, sizeof *s)))
		st = pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	const size_t m = FOURIER_SAMPLES;
	if (st == PMM_OK && !(s->line = calloc(m, sizeof *s->line)))
		st = pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	if (st == PMM_OK)
		s->nrow = m;
	for (int id = 0; st == PMM_OK && id < PMM_CH_COUNT; id++) {
		cols->idx[id] = -1;
		cols->factor[id] = 1.0;
		if (id != PMM_CH_TIME && !ft->seen[id])
			continue;
		double *x = malloc(m * sizeof *x);
		if (!x || append_column(s, x, pmm_campaign_channel_key(id)) != PMM_OK) {
			free(x);
			st = pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
			break;
		}
		cols->idx[id] = (int)s->ncol - 1;
		const double T = 2 * M_PI / r->omega;
		for (size_t i = 0; i < m; i++) {
			double t = T * (double)i / (double)m;
			if (id == PMM_CH_TIME) {
				x[i] = t;
				continue;
			}
			const double *c = ft->c[id];
			double v = c[0];
			for (int k = 1; k <= ft->ncoef; k++)
				v += c[2 * k - 1] * cos(k * r->omega * t) + c[2 * k] * sin(k * r->omega * t);
			x[i] = v;
		}
	}
	free(ft);
	if (st != PMM_OK) {
		pmm_series_free(s);
		return st;
	}
	for (size_t i = 0; i < m; i++)
		s->line[i] = 0;
	*out = s;
	return PMM_OK;
}

int pmm_run_read_raw(const pmm_campaign *c, const pmm_run *r, pmm_series **s, struct columns *cols,
		     char *note, size_t notesize, pmm_error *err)
{
	*s = NULL;
	if (note && notesize)
		note[0] = '\0';
	if (r->input == PMM_INPUT_FOURIER)
		return read_fourier(r, s, cols, err);
	pmm_series_header_info h;
	int st = pmm_series_header_fmt(r->file, &r->logs, &h, err);
	if (st != PMM_OK)
		return st;
	pmm_channel_set *set = malloc(sizeof *set);
	if (!set) {
		pmm_series_header_info_free(&h);
		return pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
	}
	st = pmm_channels_resolve(c, r, &h, set, err);
	if (note)
		snprintf(note, notesize, "%s", set->note);
	struct wanted w = {.n = 0};
	int gidx[PMM_GAUGE_MAX];
	const char *clash = NULL;
	for (int id = 0; id < PMM_CH_COUNT; id++) {
		cols->idx[id] = -1;
		cols->factor[id] = 1.0;
		if (st == PMM_OK && set->ch[id].field >= 0 &&
		    (cols->idx[id] = want_field(&w, &h, set->ch[id].field, set->ch[id].factor)) < 0)
			clash = set->ch[id].column;
	}
	for (int g = 0; g < c->ngauge; g++)
		if (st == PMM_OK && set->gauge[g].field >= 0 &&
		    (gidx[g] = want_field(&w, &h, set->gauge[g].field, set->gauge[g].factor)) < 0)
			clash = set->gauge[g].column;
	if (st == PMM_OK && clash)
		st = pmm_error_set(err, PMM_EDATA, r->file, h.line, 0,
				   "two channels (or gauges) read column '%s' in different units: map "
				   "them to different columns", clash);
	if (st == PMM_OK)
		st = pmm_series_read_fmt(r->file, &r->logs, w.name, w.n, s, err);
	pmm_series_header_info_free(&h);
	for (size_t k = 0; st == PMM_OK && k < w.n; k++)
		if (w.factor[k] != 1.0)
			for (size_t i = 0; i < (*s)->nrow; i++)
				(*s)->col[k][i] *= w.factor[k];
	/* the derived channels, in SI from their gauges */
	for (int id = 0; st == PMM_OK && id < PMM_CH_COUNT; id++) {
		const pmm_channel *ch = &c->channel[id];
		if (!set->ch[id].derived)
			continue;
		double *x = calloc((*s)->nrow ? (*s)->nrow : 1, sizeof *x);
		if (!x || append_column(*s, x, ch->expr) != PMM_OK) {
			free(x);
			st = pmm_error_set(err, PMM_ENOMEM, r->file, 0, 0, "out of memory");
			break;
		}
		for (int k = 0; k < ch->nterm; k++) {
			const double *gcol = (*s)->col[gidx[ch->term[k]]], a = ch->coef[k];
			for (size_t i = 0; i < (*s)->nrow; i++)
				x[i] += a * gcol[i];
		}
		cols->idx[id] = (int)(*s)->ncol - 1;
	}
	free(set);
	if (st != PMM_OK) {
		pmm_series_free(*s);
		*s = NULL;
	}
	return st;
}

int pmm_run_read_channels(const pmm_campaign *c, const pmm_run *r, pmm_series **s,
			  struct columns *cols, char *note, size_t notesize, pmm_error *err)
{
	int st = pmm_run_read_raw(c, r, s, cols, note, notesize, err);
	if (st == PMM_OK)
		st = pmm_preprocess_apply(c, r, *s, cols, note, notesize, err);
	if (st != PMM_OK) {
		pmm_series_free(*s);
		*s = NULL;
	}
	return st;
}
