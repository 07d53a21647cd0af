/* Manoeuvre plots like the paper's Figs. 13-19 from the CSV of `pmm sim`:
 * turning trajectories, time histories of speed, yaw rate, heading and
 * drift, zig-zag heading and rudder, spiral curves. One series per file and
 * per block (a `--side both` run writes a block per side), labelled with the
 * condition the file's comments state; trial values of a trials file
 * (pmm/trials.h) that match a block's manoeuvre, depth and side are drawn as
 * thin reference lines: advance and tactical diameter on the track, the
 * first overshoot on the zig-zag heading. */
#include "names.h"
#include "plot_private.h"

#include <pmm/trials.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const man_names[PMM_PLOT_MAN_KIND_COUNT] = {"track", "history", "zigzag", "spiral"};

PMM_NAME_PAIR(pmm_plot_man_kind_parse, pmm_plot_man_kind_name, man_names, PMM_PLOT_MAN_KIND_COUNT)

static const char *const unit_names[PMM_PLOT_UNIT_COUNT] = {
	[PMM_PLOT_UNIT_M] = "m", [PMM_PLOT_UNIT_KM] = "km", [PMM_PLOT_UNIT_L] = "L"};

PMM_NAME_PAIR(pmm_plot_length_unit_parse, pmm_plot_length_unit_name, unit_names, PMM_PLOT_UNIT_COUNT)

void pmm_plot_man_opts_default(pmm_plot_man_opts *o, int kind)
{
	memset(o, 0, sizeof *o);
	o->kind = kind;
	o->unit = PMM_PLOT_UNIT_L;
	o->lpp = NAN;
}

/* One block of one file and what the file's comments say about it. */
struct block {
	pmm_plot_table *t;
	size_t index;
	double h_T;  /* NaN when the file does not say */
	double lpp;  /* m, NaN when unknown */
	int side;    /* +1, -1, 0 unknown */
	char label[128];
};

struct man {
	const pmm_plot_man_opts *o;
	pmm_plot_table **tables;
	size_t ntables;
	struct block *b;
	size_t nb;
	pmm_trials *trials;
	double *x, *y; /* scratch, as long as the longest table */
};

static const char *base_name(const char *path)
{
	const char *s = strrchr(path, '/');
	return s ? s + 1 : path;
}

/* The number after key in the first comment holding key, else NaN. */
static double number_after(const pmm_plot_table *t, const char *key)
{
	for (size_t i = 0; i < t->ncomment; i++) {
		const char *s = strstr(t->comment[i], key);
		if (s)
			return strtod(s + strlen(key), NULL);
	}
	return NAN;
}

static int block_side(const pmm_plot_table *t, size_t b)
{
	const char *c = pmm_plot_table_comment_before(t, t->block_line[b], "side ");
	if (!c)
		return 0;
	return !strncmp(c + 5, "starboard", 9) ? 1 : !strncmp(c + 5, "port", 4) ? -1 : 0;
}

/* The text of column name in the first row of block b, or NULL. */
static const char *block_cell(const pmm_plot_table *t, size_t b, const char *name)
{
	int j = pmm_plot_table_find(t, name);
	for (size_t i = 0; j >= 0 && i < t->nrow; i++)
		if (t->block[i] == b)
			return t->cell[i * t->ncol + (size_t)j];
	return NULL;
}

/* The condition, ship length and side of a block: from the columns h_T,
 * L [m] and side (pmm sim's tidy CSV), else from the '#' lines of files
 * written with --comments or by older versions. */
static void describe(struct block *B, const char *path, double lpp_opt)
{
	const pmm_plot_table *t = B->t;
	const char *h = block_cell(t, B->index, "h_T"), *L = block_cell(t, B->index, "L [m]"),
		   *sd = block_cell(t, B->index, "side");
	B->h_T = h && *h ? strtod(h, NULL) : number_after(t, "condition h/T ");
	B->lpp = !isnan(lpp_opt) ? lpp_opt : L && *L ? strtod(L, NULL) : number_after(t, "L = ");
	B->side = sd ? (!strcmp(sd, "starboard") ? 1 : !strcmp(sd, "port") ? -1 : 0) : block_side(t, B->index);
	int n = isnan(B->h_T) ? snprintf(B->label, sizeof B->label, "%s", base_name(path))
			      : snprintf(B->label, sizeof B->label, "h/T %.3g", B->h_T);
	if (B->side && n > 0 && (size_t)n < sizeof B->label)
		snprintf(B->label + n, sizeof B->label - (size_t)n, ", %s", B->side > 0 ? "starboard" : "port");
}

/* Two blocks with one label (the same condition in two files): add the file. */
static void disambiguate(struct man *M, const char *const *paths)
{
	for (size_t i = 0; i < M->nb; i++)
		for (size_t j = i + 1; j < M->nb; j++)
			if (!strcmp(M->b[i].label, M->b[j].label)) {
				size_t fi = 0;
				while (M->tables[fi] != M->b[j].t)
					fi++;
				size_t n = strlen(M->b[j].label);
				snprintf(M->b[j].label + n, sizeof M->b[j].label - n, " (%s)", base_name(paths[fi]));
			}
}

static int read_sources(struct man *M, const char *const *paths, size_t n, pmm_error *err)
{
	M->tables = calloc(n, sizeof *M->tables);
	if (!M->tables)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	size_t nb = 0, longest = 1;
	for (size_t i = 0; i < n; i++) {
		int st = pmm_plot_table_read(paths[i], &M->tables[i], err);
		if (st != PMM_OK)
			return st;
		M->ntables++;
		if (!M->tables[i]->nrow)
			return pmm_error_set(err, PMM_EDATA, paths[i], 0, 0, "no rows: nothing to plot");
		nb += M->tables[i]->nblock;
		if (M->tables[i]->nrow > longest)
			longest = M->tables[i]->nrow;
	}
	M->b = calloc(nb, sizeof *M->b);
	M->x = malloc(longest * sizeof *M->x);
	M->y = malloc(longest * sizeof *M->y);
	if (!M->b || !M->x || !M->y)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	for (size_t i = 0; i < n; i++)
		for (size_t k = 0; k < M->tables[i]->nblock; k++) {
			struct block *B = &M->b[M->nb++];
			B->t = M->tables[i];
			B->index = k;
			describe(B, paths[i], M->o->lpp);
		}
	disambiguate(M, paths);
	return PMM_OK;
}

/* The rows of block B as (x, y) = (scale_x * xcol, scale_y * ycol). */
static int block_xy(struct man *M, const struct block *B, const char *xcol, double sx, const char *ycol,
		    double sy, size_t *n, pmm_error *err)
{
	const double *xv, *yv;
	int st = pmm_plot_table_numbers(B->t, xcol, &xv, err);
	if (st == PMM_OK)
		st = pmm_plot_table_numbers(B->t, ycol, &yv, err);
	if (st != PMM_OK)
		return st == PMM_ENOTFOUND ? PMM_EPARSE : st;
	*n = 0;
	for (size_t i = 0; i < B->t->nrow; i++)
		if (B->t->block[i] == B->index) {
			M->x[*n] = sx * xv[i];
			M->y[*n] = sy * yv[i];
			(*n)++;
		}
	return PMM_OK;
}

static int add_block_series(pmm_plot *p, int panel, struct man *M, size_t b, const char *xcol, double sx,
			    const char *ycol, double sy, int draw, pmm_error *err)
{
	size_t n;
	int st = block_xy(M, &M->b[b], xcol, sx, ycol, sy, &n, err);
	if (st == PMM_OK && n)
		st = pmm_plot_add_series(p, panel, M->b[b].label, M->x, M->y, n, draw, (int)b);
	return st;
}

static int set_axes(pmm_plot *p, int panel, const char *xl, const char *yl, const char *title, int equal,
		    int zero, int legend)
{
	pmm_plot_axes a;
	pmm_plot_axes_default(&a);
	a.xlabel = xl;
	a.ylabel = yl;
	a.title = title;
	a.equal = equal;
	a.zero_line = zero;
	a.legend = legend;
	return pmm_plot_set_axes(p, panel, &a);
}

/* ---- trials ---- */

static int trial_matches(const pmm_trial *tr, int kind, const struct block *B)
{
	return tr->kind == kind && isfinite(tr->trial) && !isnan(B->h_T) && fabs(tr->h_T - B->h_T) < 0.05 &&
	       (!B->side || !tr->side || tr->side == B->side);
}

/* The side a trial line is drawn on: the trial's, else (a trial that does
 * not state its side) the block's, else starboard. */
static double trial_side(const pmm_trial *tr, const struct block *B)
{
	return tr->side ? tr->side : B->side ? B->side : 1;
}

/* A thin reference line from (x0, y0) to (x1, y1). */
static int reference_line(pmm_plot *p, int panel, const char *label, double x0, double y0, double x1,
			  double y1, int style)
{
	double x[2] = {x0, x1}, y[2] = {y0, y1};
	return pmm_plot_add_series(p, panel, label, x, y, 2, PMM_PLOT_LINE | PMM_PLOT_THIN, style);
}

/* A trial length in the track's unit; NaN when it cannot be converted. */
static double track_length(const pmm_trial *tr, const struct block *B, int unit)
{
	double m = !strcmp(tr->unit, "m") ? tr->trial : !strcmp(tr->unit, "L") ? tr->trial * B->lpp : NAN;
	if (unit == PMM_PLOT_UNIT_L)
		return !strcmp(tr->unit, "L") ? tr->trial : m / B->lpp;
	return unit == PMM_PLOT_UNIT_KM ? m / 1000.0 : m;
}

static int track_trials(pmm_plot *p, struct man *M, size_t b, const double range[4])
{
	const struct block *B = &M->b[b];
	int st = PMM_OK;
	for (size_t i = 0; st == PMM_OK && M->trials && i < M->trials->n; i++) {
		const pmm_trial *tr = &M->trials->row[i];
		if (!trial_matches(tr, PMM_SIM_TURN, B))
			continue;
		double v = track_length(tr, B, M->o->unit);
		char label[192];
		snprintf(label, sizeof label, "trial %s, %s", tr->measure, B->label);
		if (!isfinite(v))
			continue;
		if (!strcmp(tr->measure, "advance"))
			st = reference_line(p, 0, label, range[0], v, range[1], v, (int)b);
		else if (!strcmp(tr->measure, "tactical diameter"))
			st = reference_line(p, 0, label, trial_side(tr, B) * v, range[2], trial_side(tr, B) * v,
					    range[3], (int)b);
	}
	return st;
}

static int zigzag_trials(pmm_plot *p, struct man *M, size_t b, double t0, double t1)
{
	const struct block *B = &M->b[b];
	int st = PMM_OK;
	for (size_t i = 0; st == PMM_OK && M->trials && i < M->trials->n; i++) {
		const pmm_trial *tr = &M->trials->row[i];
		if (!trial_matches(tr, PMM_SIM_ZIGZAG, B) || strcmp(tr->measure, "overshoot 1") ||
		    strcmp(tr->unit, "deg") || !isfinite(tr->psi))
			continue;
		/* the first overshoot is past the second execute heading (the first
		 * reversal), on the first side */
		double level = trial_side(tr, B) * (tr->psi + tr->trial);
		char label[192];
		snprintf(label, sizeof label, "trial 1st overshoot %.3g°, %s", tr->trial, B->label);
		st = reference_line(p, 0, label, t0, level, t1, level, (int)b);
	}
	return st;
}

/* ---- the figures ---- */

static void track_columns(const struct man *M, const struct block *B, const char **xc, const char **yc,
			  double *s, const char **unit)
{
	int u = M->o->unit;
	if (u == PMM_PLOT_UNIT_L && pmm_plot_table_find(B->t, "x0 [L]") >= 0) {
		*xc = "y0 [L]";
		*yc = "x0 [L]";
		*s = 1.0;
	} else {
		*xc = "y0 [m]";
		*yc = "x0 [m]";
		*s = u == PMM_PLOT_UNIT_KM ? 1e-3 : u == PMM_PLOT_UNIT_L ? 1.0 / B->lpp : 1.0;
	}
	*unit = u == PMM_PLOT_UNIT_L ? "L" : u == PMM_PLOT_UNIT_KM ? "km" : "m";
}

static int build_track(pmm_plot *p, struct man *M, pmm_error *err)
{
	char xl[64], yl[64];
	const char *xc, *yc, *unit = "L";
	int st = PMM_OK;
	for (size_t b = 0; st == PMM_OK && b < M->nb; b++) {
		double s;
		track_columns(M, &M->b[b], &xc, &yc, &s, &unit);
		if (!isfinite(s))
			return pmm_error_set(err, PMM_EDATA, M->b[b].t->path, 0, 0,
					     "the ship length is unknown (no 'L = ... m' comment): use m or km");
		st = add_block_series(p, 0, M, b, xc, s, yc, s, PMM_PLOT_LINE, err);
	}
	/* trial lines span the plotted ships' range */
	double range[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
	for (size_t i = 0; st == PMM_OK && i < p->panel[0].ns; i++)
		for (size_t k = 0; k < p->panel[0].s[i].n; k++) {
			range[0] = fmin(range[0], p->panel[0].s[i].y[k]);
			range[1] = fmax(range[1], p->panel[0].s[i].y[k]);
			range[2] = fmin(range[2], p->panel[0].s[i].x[k]);
			range[3] = fmax(range[3], p->panel[0].s[i].x[k]);
		}
	double xrange[4] = {range[2], range[3], range[0], range[1]};
	for (size_t b = 0; st == PMM_OK && b < M->nb; b++)
		st = track_trials(p, M, b, xrange);
	snprintf(xl, sizeof xl, "y0 (to starboard) [%s]", unit);
	snprintf(yl, sizeof yl, "x0 (along the approach) [%s]", unit);
	if (st == PMM_OK)
		st = set_axes(p, 0, xl, yl, "turning trajectory", 1, 0, PMM_PLOT_LEGEND_AUTO);
	return st == PMM_OK ? pmm_plot_set_title(p, "Turning trajectory (full-scale track)") : st;
}

static int build_history(pmm_plot *p, struct man *M, pmm_error *err)
{
	static const char *const col[4] = {"U [kn]", "r [deg/s]", "psi [deg]", "beta [deg]"};
	static const char *const ylab[4] = {"U [kn]", "r [deg/s]", "ψ [deg]", "β [deg]"};
	static const char *const title[4] = {"speed", "yaw rate", "heading", "drift angle"};
	int st = PMM_OK;
	for (int k = 0; st == PMM_OK && k < 4; k++) {
		st = set_axes(p, k, "t [s]", ylab[k], title[k], 0, k > 0,
			      k == 0 ? PMM_PLOT_LEGEND_AUTO : PMM_PLOT_LEGEND_NONE);
		for (size_t b = 0; st == PMM_OK && b < M->nb; b++)
			st = add_block_series(p, k, M, b, "t [s]", 1, col[k], 1, PMM_PLOT_LINE, err);
	}
	return st == PMM_OK ? pmm_plot_set_title(p, "Time histories") : st;
}

static int build_zigzag(pmm_plot *p, struct man *M, pmm_error *err)
{
	int st = set_axes(p, 0, "t [s]", "ψ [deg]", "heading", 0, 1, PMM_PLOT_LEGEND_AUTO);
	if (st == PMM_OK)
		st = set_axes(p, 1, "t [s]", "δ [deg] (model's sign)", "rudder angle", 0, 1, PMM_PLOT_LEGEND_NONE);
	if (st == PMM_OK)
		st = pmm_plot_set_row_weight(p, 1, 0.6);
	for (size_t b = 0; st == PMM_OK && b < M->nb; b++) {
		st = add_block_series(p, 0, M, b, "t [s]", 1, "psi [deg]", 1, PMM_PLOT_LINE, err);
		if (st == PMM_OK)
			st = add_block_series(p, 1, M, b, "t [s]", 1, "delta [deg]", 1, PMM_PLOT_LINE, err);
		size_t n;
		if (st == PMM_OK && (st = block_xy(M, &M->b[b], "t [s]", 1, "t [s]", 1, &n, err)) == PMM_OK && n)
			st = zigzag_trials(p, M, b, M->x[0], M->x[n - 1]);
	}
	return st == PMM_OK ? pmm_plot_set_title(p, "Zig-zag manoeuvre") : st;
}

static int build_spiral(pmm_plot *p, struct man *M, pmm_error *err)
{
	int st = set_axes(p, 0, "δ [deg] (model's sign)", "r' [-]", "spiral: steady yaw rate", 0, 1,
			  PMM_PLOT_LEGEND_AUTO);
	for (size_t b = 0; st == PMM_OK && b < M->nb; b++)
		st = add_block_series(p, 0, M, b, "delta [deg]", 1, "r' [-]", 1, PMM_PLOT_LINE_MARKERS, err);
	return st == PMM_OK ? pmm_plot_set_title(p, "Spiral curves") : st;
}

static int build(struct man *M, pmm_plot **out, pmm_error *err)
{
	static const int rows[PMM_PLOT_MAN_KIND_COUNT] = {1, 2, 2, 1}, cols[PMM_PLOT_MAN_KIND_COUNT] = {1, 2, 1, 1};
	pmm_plot *p = pmm_plot_new(rows[M->o->kind], cols[M->o->kind]);
	if (!p)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	int st;
	switch (M->o->kind) {
	case PMM_PLOT_MAN_TRACK: st = build_track(p, M, err); break;
	case PMM_PLOT_MAN_HISTORY: st = build_history(p, M, err); break;
	case PMM_PLOT_MAN_ZIGZAG: st = build_zigzag(p, M, err); break;
	default: st = build_spiral(p, M, err); break;
	}
	if (st != PMM_OK) {
		if (err && err->code == PMM_OK)
			pmm_error_set(err, st, NULL, 0, 0, "cannot build the figure: %s", pmm_error_string(st));
		pmm_plot_free(p);
		return st;
	}
	*out = p;
	return PMM_OK;
}

int pmm_plot_manoeuvre(const char *const *paths, size_t n, const pmm_plot_man_opts *o, pmm_plot **out,
		       pmm_error *err)
{
	if (!paths || !n || n > PMM_PLOT_STYLES * 4 || !out || !o || o->kind < 0 ||
	    o->kind >= PMM_PLOT_MAN_KIND_COUNT || o->unit < PMM_PLOT_UNIT_M || o->unit > PMM_PLOT_UNIT_L)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "bad arguments to pmm_plot_manoeuvre");
	*out = NULL;
	pmm_error_clear(err);
	struct man M = {o, NULL, 0, NULL, 0, NULL, NULL, NULL};
	int st = read_sources(&M, paths, n, err);
	if (st == PMM_OK && o->trials)
		st = pmm_trials_read(o->trials, &M.trials, err);
	if (st == PMM_OK)
		st = build(&M, out, err);
	for (size_t i = 0; i < M.ntables; i++)
		pmm_plot_table_free(M.tables[i]);
	free(M.tables);
	free(M.b);
	free(M.x);
	free(M.y);
	pmm_trials_free(M.trials);
	return st;
}
