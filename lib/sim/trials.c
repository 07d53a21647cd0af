/* The trial-values file: one CSV row per full-scale trial value (or quoted
 * prediction) with the manoeuvre that produced it, read through the shared
 * small-CSV reader with line and field numbers in every error; and the glue
 * that turns a row into a manoeuvre and reads the matching prediction out of
 * a simulation result. */
#include <pmm/trials.h>

#include "csvtext.h"
#include "grow.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum col { C_MAN, C_HT, C_SPEED, C_SIDE, C_RUDDER, C_PSI, C_MEASURE, C_TRIAL,
	   C_PAPER, C_UNIT, C_SOURCE, C_NOTE, C_COUNT, C_SD = C_COUNT, C_ALL };

static const char *const col_name[C_ALL] = {
	"manoeuvre", "h/T", "speed_kn", "side", "rudder_deg", "psi_deg",
	"measure", "trial", "paper", "unit", "source", "note", "uncertainty",
};

static const char *const units[] = { "deg", "m", "s", "kn", "deg/s", "L", "-" };

typedef struct reader {
	const char *path;
	pmm_error *err;
	int col[C_ALL]; /* field index of each column; the optional ones -1 when absent */
	int have_header;
	pmm_trials *t;
	size_t cap;
} reader;

static int header(reader *rd, long line, char **f, size_t n)
{
	for (int c = 0; c < C_COUNT; c++) {
		rd->col[c] = -1;
		for (size_t i = 0; i < n; i++)
			if (!strcmp(f[i], col_name[c]))
				rd->col[c] = (int)i;
		if (rd->col[c] < 0)
			return pmm_error_set(rd->err, PMM_EPARSE, rd->path, line, 0,
					     "header: missing column '%s'", col_name[c]);
	}
	rd->col[C_SD] = -1;
	for (size_t i = 0; i < n; i++)
		if (!strcmp(f[i], col_name[C_SD]))
			rd->col[C_SD] = (int)i;
	rd->have_header = 1;
	return PMM_OK;
}

/* A number field; empty gives NaN when allowed. */
static int number(reader *rd, long line, char **f, int c, int empty_ok,
		  double *out)
{
	const char *s = f[rd->col[c]];
	if (!*s) {
		*out = NAN;
		return empty_ok ? PMM_OK
				: pmm_error_set(rd->err, PMM_EPARSE, rd->path, line, rd->col[c] + 1,
						"%s: a number is required", col_name[c]);
	}
	char *end;
	errno = 0;
	double v = strtod(s, &end);
	if (errno || *end || !isfinite(v))
		return pmm_error_set(rd->err, PMM_EPARSE, rd->path, line, rd->col[c] + 1,
				     "%s: '%s' is not a finite number", col_name[c], s);
	*out = v;
	return PMM_OK;
}

static int text(reader *rd, long line, char **f, int c, char *dst, size_t size)
{
	const char *s = f[rd->col[c]];
	if (strlen(s) >= size)
		return pmm_error_set(rd->err, PMM_EDATA, rd->path, line, rd->col[c] + 1,
				     "%s: longer than %zu characters", col_name[c], size - 1);
	memcpy(dst, s, strlen(s) + 1);
	return PMM_OK;
}

static int words(reader *rd, long line, char **f, pmm_trial *t)
{
	int st = PMM_OK;
	t->kind = pmm_sim_kind_parse(f[rd->col[C_MAN]]);
	if (t->kind < 0)
		return pmm_error_set(rd->err, PMM_EPARSE, rd->path, line, rd->col[C_MAN] + 1,
				     "unknown manoeuvre '%s'", f[rd->col[C_MAN]]);
	const char *side = f[rd->col[C_SIDE]];
	if (!strcmp(side, "starboard") || !strcmp(side, "stbd"))
		t->side = 1;
	else if (!strcmp(side, "port"))
		t->side = -1;
	else if (!*side)
		t->side = 0; /* not stated: verify sails both sides */
	else
		return pmm_error_set(rd->err, PMM_EPARSE, rd->path, line, rd->col[C_SIDE] + 1,
				     "side '%s': starboard, port, or empty when the source does not say",
				     side);
	if ((st = text(rd, line, f, C_MEASURE, t->measure, sizeof t->measure)) ||
	    (st = text(rd, line, f, C_UNIT, t->unit, sizeof t->unit)) ||
	    (st = text(rd, line, f, C_SOURCE, t->source, sizeof t->source)) ||
	    (st = text(rd, line, f, C_NOTE, t->note, sizeof t->note)))
		return st;
	if (!t->measure[0])
		return pmm_error_set(rd->err, PMM_EPARSE, rd->path, line, rd->col[C_MEASURE] + 1,
				     "measure: a name is required");
	for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
		if (!strcmp(t->unit, units[i]))
			return PMM_OK;
	return pmm_error_set(rd->err, PMM_EPARSE, rd->path, line, rd->col[C_UNIT] + 1,
			     "unit '%s': one of deg, m, s, kn, deg/s, L, -", t->unit);
}

static int numbers(reader *rd, long line, char **f, pmm_trial *t)
{
	int st;
	if ((st = number(rd, line, f, C_HT, 0, &t->h_T)) ||
	    (st = number(rd, line, f, C_SPEED, 0, &t->speed_kn)) ||
	    (st = number(rd, line, f, C_RUDDER, 0, &t->rudder)) ||
	    (st = number(rd, line, f, C_PSI, 1, &t->psi)) ||
	    (st = number(rd, line, f, C_TRIAL, 1, &t->trial)) ||
	    (st = number(rd, line, f, C_PAPER, 1, &t->paper)))
		return st;
	t->sd = NAN;
	if (rd->col[C_SD] >= 0 && (st = number(rd, line, f, C_SD, 1, &t->sd)))
		return st;
	if (!(isnan(t->sd) || t->sd > 0.0))
		return pmm_error_set(rd->err, PMM_EDATA, rd->path, line, rd->col[C_SD] + 1,
				     "uncertainty: a standard deviation > 0, or empty");
	if (!(t->h_T > 0.0) || !(t->speed_kn > 0.0) || !(t->rudder >= 0.0 && t->rudder <= 90.0))
		return pmm_error_set(rd->err, PMM_EDATA, rd->path, line, 0,
				     "h/T and speed must be > 0, the rudder angle in [0, 90] deg");
	if (t->kind == PMM_SIM_ZIGZAG && !(t->psi > 0.0 && t->psi < 180.0))
		return pmm_error_set(rd->err, PMM_EDATA, rd->path, line, rd->col[C_PSI] + 1,
				     "a zig-zag needs psi_deg in (0, 180)");
	return PMM_OK;
}

static int on_row(void *user, long line, char **f, size_t n)
{
	reader *rd = user;
	if (!rd->have_header)
		return header(rd, line, f, n);
	int maxcol = 0;
	for (int c = 0; c < C_ALL; c++)
		maxcol = rd->col[c] > maxcol ? rd->col[c] : maxcol;
	if ((int)n <= maxcol)
		return pmm_error_set(rd->err, PMM_EPARSE, rd->path, line, (long)n,
				     "%zu fields, the header has more", n);
	pmm_trial *p = pmm_grow(rd->t->row, rd->t->n, &rd->cap, sizeof *p, 16);
	if (!p)
		return pmm_error_set(rd->err, PMM_ENOMEM, rd->path, line, 0, "out of memory");
	rd->t->row = p;
	pmm_trial *t = &rd->t->row[rd->t->n];
	memset(t, 0, sizeof *t);
	t->line = line;
	int st = words(rd, line, f, t);
	if (!st)
		st = numbers(rd, line, f, t);
	if (!st)
		rd->t->n++;
	return st;
}

int pmm_trials_read(const char *path, pmm_trials **out, pmm_error *err)
{
	pmm_error_clear(err);
	if (!path || !out)
		return PMM_EINVAL;
	*out = NULL;
	pmm_trials *t = calloc(1, sizeof *t);
	if (!t)
		return PMM_ENOMEM;
	reader rd = { .path = path, .err = err, .t = t };
	int st = pmm_csv_each_row(path, on_row, &rd, err);
	if (!st && t->n == 0)
		st = pmm_error_set(err, PMM_EDATA, path, 0, 0, "no trial rows");
	if (st) {
		pmm_trials_free(t);
		return st;
	}
	*out = t;
	return PMM_OK;
}

void pmm_trials_free(pmm_trials *t)
{
	if (!t)
		return;
	free(t->row);
	free(t);
}

int pmm_trials_manoeuvre(const pmm_trial *t, const pmm_sim_ship_info *info,
			pmm_sim_manoeuvre *m)
{
	if (!t || !info || !m)
		return PMM_EINVAL;
	pmm_sim_manoeuvre_default(m, t->kind);
	if (t->side)
		m->side = t->side;
	m->rudder = t->rudder;
	if (!isnan(t->psi))
		m->psi = t->psi;
	double U0_full = info->U0 * sqrt(info->scale);
	m->speed = t->speed_kn * PMM_SIM_KNOT / U0_full;
	return PMM_OK;
}

double pmm_trials_predicted(const pmm_trial *t, const pmm_sim_result *r)
{
	for (size_t i = 0; i < r->nmeasure; i++) {
		const pmm_sim_measure *m = &r->measure[i];
		if (strcmp(m->name, t->measure))
			continue;
		if (!strcmp(t->unit, m->unit))
			return m->value;
		if (!strcmp(t->unit, "L") && m->length)
			return m->value / r->L;
		return NAN;
	}
	return NAN;
}
