/* Fit plots like the paper's Figs. 3-12: the steady forces of static drift
 * and rudder runs against the angle, and the first-harmonic components of
 * pure sway, yaw and surge runs against the motion amplitudes, per depth,
 * from the CSV of `pmm harmonics`; each with the model's curve and a panel
 * of residuals (test minus model). The model's value for a steady run is the
 * model at the run's state; for a dynamic run it is the model's describing
 * function: the model evaluated along one cycle of the motion rebuilt from
 * the amplitudes and projected on the same cos/sin as the analysis
 * (docs/harmonics.md), so that the curve and the residuals use the same
 * convention as the data. */
#include "names.h"
#include "plot_private.h"

#include <pmm/condition.h>
#include <pmm/analysis.h>
#include <pmm/kinematics.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define CYCLE_POINTS 256  /* exact for polynomial terms of degree < 256 */
#define NQ 2              /* quantities per equation: mean, or out and in */

struct kind_def {
	char mode;
	const char *title;
	int dynamic;
	int yaw_phase;  /* components as in yaw (eq. 3): in = cos, out = sin */
	int nq;
	const char *xcol[NQ], *xlabel[NQ], *part[NQ], *qtitle[NQ];
	unsigned eqs;
	const char *also;  /* steady: modes drawn beside mode, as families of curves ("" none) */
};

#define EQ_BIT(e) (1u << (e))
#define XYN (EQ_BIT(PMM_EQ_X) | EQ_BIT(PMM_EQ_Y) | EQ_BIT(PMM_EQ_N))
#define YN (EQ_BIT(PMM_EQ_Y) | EQ_BIT(PMM_EQ_N))

static const struct kind_def kinds[PMM_PLOT_FIT_KIND_COUNT] = {
	{PMM_MODE_A, "static drift (mode A)", 0, 0, 1, {"beta [deg]"}, {"β [deg]"}, {"0"},
	 {"against drift angle"}, XYN, "G"},
	{PMM_MODE_B, "static rudder (mode B)", 0, 0, 1, {"delta [deg]"}, {"δ [deg]"}, {"0"},
	 {"against rudder angle"}, XYN, "G"},
	{PMM_MODE_C, "pure sway (mode C)", 1, 0, 2, {"v'a", "v.'a"}, {"v'a [-]", "v̇'a [-]"},
	 {"out", "in"}, {"out-of-phase", "in-phase"}, YN, ""},
	{PMM_MODE_D, "yaw (mode D)", 1, 1, 2, {"r'a", "r.'a"}, {"r'a [-]", "ṙ'a [-]"}, {"out", "in"},
	 {"out-of-phase", "in-phase"}, YN, ""},
	{PMM_MODE_F, "surge (mode F)", 1, 0, 2, {"u'a", "u.'a"}, {"u'a [-]", "u̇'a [-]"},
	 {"out", "in"}, {"out-of-phase", "in-phase"}, EQ_BIT(PMM_EQ_X), ""},
	{PMM_MODE_H, "rotating arm (mode H)", 0, 0, 1, {"r'a"}, {"r' [-]"}, {"0"},
	 {"against yaw rate"}, XYN, ""},
};

static const char eq_letter[PMM_EQ_COUNT] = {'X', 'Y', 'N'};

/* the kinds' names, as pmm plot fit takes them */
static const char *const kind_names[PMM_PLOT_FIT_KIND_COUNT] = {
	[PMM_PLOT_FIT_DRIFT] = "drift", [PMM_PLOT_FIT_RUDDER] = "rudder", [PMM_PLOT_FIT_SWAY] = "sway",
	[PMM_PLOT_FIT_YAW] = "yaw",     [PMM_PLOT_FIT_SURGE] = "surge",   [PMM_PLOT_FIT_ARM] = "arm"};

PMM_NAME_PAIR(pmm_plot_fit_kind_parse, pmm_plot_fit_kind_name, kind_names, PMM_PLOT_FIT_KIND_COUNT)

void pmm_plot_fit_opts_default(pmm_plot_fit_opts *o, int kind)
{
	memset(o, 0, sizeof *o);
	o->kind = kind;
	o->eta = 1.0;
	o->beta = 0.0;
	o->residuals = 1;
	o->samples = 101;
}

/* ---- the runs of the table ---- */

struct run {
	int mode;
	double h_T, Fn, beta, delta, eta, omega;
	double x[NQ];
	double y[PMM_EQ_COUNT][NQ];
	int included; /* forces include the model's inertia */
	size_t group;
};

struct group {
	int mode;
	double h_T, Fn, eta, beta, delta, omega;
	size_t n;
	int included;
	pmm_model_compiled *model; /* NULL: no curve */
	double mass[PMM_MASS_COUNT];
};

struct fit {
	const struct kind_def *k;
	const pmm_plot_fit_opts *o;
	int families;  /* steady: the runs include another mode's or vary the off-axis angles */
	struct run *run;
	size_t nrun;
	struct group *group;
	size_t ngroup;
	unsigned eqs;
	int neq;
};

struct columns {
	const double *h_T, *Fn, *beta, *delta, *eta, *omega, *x[NQ], *y[PMM_EQ_COUNT][NQ];
	int mode, flags, inertia;
};

static int need(pmm_plot_table *t, const char *name, const double **v, pmm_error *err)
{
	return pmm_plot_table_numbers(t, name, v, err);
}

static int text_column(const pmm_plot_table *t, const char *name, int *col, pmm_error *err)
{
	*col = pmm_plot_table_find(t, name);
	if (*col < 0)
		return pmm_error_set(err, PMM_EPARSE, t->path, t->header_line, 0,
				     "no column '%s': not a `pmm harmonics` CSV table", name);
	return PMM_OK;
}

static int find_columns(pmm_plot_table *t, const struct fit *f, struct columns *c, pmm_error *err)
{
	int st;
	if ((st = text_column(t, "mode", &c->mode, err)) || (st = text_column(t, "flags", &c->flags, err)) ||
	    (st = need(t, "h_T", &c->h_T, err)) || (st = need(t, "Fn", &c->Fn, err)) ||
	    (st = need(t, "beta [deg]", &c->beta, err)) || (st = need(t, "delta [deg]", &c->delta, err)) ||
	    (st = need(t, "eta", &c->eta, err)) || (st = need(t, "omega' [-]", &c->omega, err)))
		return st == PMM_ENOTFOUND ? PMM_EPARSE : st;
	c->inertia = pmm_plot_table_find(t, "inertia");
	for (int q = 0; q < f->k->nq; q++) {
		if ((st = need(t, f->k->xcol[q], &c->x[q], err)))
			return st == PMM_ENOTFOUND ? PMM_EPARSE : st;
		for (int e = 0; e < PMM_EQ_COUNT; e++) {
			if (!(f->eqs & EQ_BIT(e)))
				continue;
			char name[16];
			snprintf(name, sizeof name, "%c'%s", eq_letter[e], f->k->part[q]);
			if ((st = need(t, name, &c->y[e][q], err)))
				return st == PMM_ENOTFOUND ? PMM_EPARSE : st;
		}
	}
	return PMM_OK;
}

/* The second key of a group: eta for steady kinds, the drift for dynamic ones. */
static double second_key(const struct fit *f, const struct run *r)
{
	return f->k->dynamic ? r->beta : r->eta;
}

/* Steady kinds: one family of curves per value of each angle off the x axis
 * (delta against beta, beta against delta, both against r'), and per mode,
 * so that a drift-and-rudder run never joins a curve of static drift or
 * static rudder runs, nor the beta = 0 or delta = 0 curve. */
static int same_family(const struct fit *f, const struct group *G, const struct run *r)
{
	if (f->k->dynamic)
		return 1;
	const pmm_mode_varied x = pmm_mode_find(f->k->mode)->varied;
	const double tol = 0.5;  /* deg */
	return G->mode == r->mode && (x == PMM_VARIED_DRIFT || fabs(G->beta - r->beta) < tol) &&
	       (x == PMM_VARIED_RUDDER || fabs(G->delta - r->delta) < tol);
}

static size_t find_group(struct fit *f, const struct run *r)
{
	for (size_t g = 0; g < f->ngroup; g++) {
		const struct group *G = &f->group[g];
		double k2 = f->k->dynamic ? G->beta : G->eta;
		double tol = f->k->dynamic ? 0.5 : 0.01;
		if (fabs(G->h_T - r->h_T) < 1e-6 * fmax(1, r->h_T) && fabs(G->Fn - r->Fn) < 1e-3 &&
		    fabs(k2 - second_key(f, r)) < tol && same_family(f, G, r))
			return g;
	}
	struct group G = {r->mode, r->h_T, r->Fn, r->eta, r->beta, r->delta, r->omega, 0, r->included, NULL, {0}};
	f->group[f->ngroup] = G;
	return f->ngroup++;
}

/* astern[i]: row i belongs to an astern block, by the campaign fit's own
 * rule (pmm_condition_regime) applied to the table's rows of every
 * mode: their h/T, Fn, eta and whether they are flagged. */
static int astern_rows(const pmm_plot_table *t, const struct columns *c, unsigned char *astern,
		       pmm_error *err)
{
	pmm_run_result *r = calloc(t->nrow ? t->nrow : 1, sizeof *r);
	if (!r)
		return pmm_error_set(err, PMM_ENOMEM, t->path, 0, 0, "out of memory");
	for (size_t i = 0; i < t->nrow; i++) {
		r[i].h_T = c->h_T[i];
		r[i].Fn = c->Fn[i];
		r[i].eta = c->eta[i];
		r[i].flags = strcmp(pmm_plot_table_text(t, i, c->flags), "ok") != 0;
	}
	for (size_t i = 0; i < t->nrow; i++) {
		double h, fn;
		pmm_condition_of_run(&r[i], &h, &fn);
		astern[i] = pmm_condition_regime(r, t->nrow, h, fn) == PMM_REGIME_ASTERN;
	}
	free(r);
	return PMM_OK;
}

static int keep_run(const struct fit *f, const struct run *r, pmm_plot_fit_info *info)
{
	const pmm_plot_fit_opts *o = f->o;
	if (!f->k->dynamic && !isnan(o->eta) && !(fabs(r->eta - o->eta) <= 0.01)) {
		info->runs_filtered++;
		return 0;
	}
	if (f->k->dynamic && !isnan(o->beta) && !(fabs(r->beta - o->beta) <= 0.5)) {
		info->runs_filtered++;
		return 0;
	}
	return 1;
}

static void take_run(const struct columns *c, const pmm_plot_table *t, size_t i, const struct fit *f,
		     struct run *r)
{
	r->mode = pmm_plot_table_text(t, i, c->mode)[0];
	r->h_T = c->h_T[i];
	r->Fn = c->Fn[i];
	r->beta = c->beta[i];
	r->delta = c->delta[i];
	r->eta = c->eta[i];
	r->omega = c->omega[i];
	r->included = c->inertia >= 0 && !strcmp(pmm_plot_table_text(t, i, c->inertia), "included");
	for (int q = 0; q < f->k->nq; q++) {
		r->x[q] = c->x[q][i];
		for (int e = 0; e < PMM_EQ_COUNT; e++)
			r->y[e][q] = f->eqs & EQ_BIT(e) ? c->y[e][q][i] : NAN;
	}
}

/* A condition's curve uses the mean state of its runs (they agree within
 * the grouping tolerances). omega' is NaN for steady runs. */
static void group_means(struct fit *f)
{
	for (size_t g = 0; g < f->ngroup; g++) {
		struct group *G = &f->group[g];
		double s[4] = {0, 0, 0, 0};
		for (size_t i = 0; i < f->nrun; i++)
			if (f->run[i].group == g) {
				s[0] += f->run[i].eta;
				s[1] += f->run[i].beta;
				s[2] += f->run[i].delta;
				s[3] += f->run[i].omega;
			}
		G->eta = s[0] / (double)G->n;
		G->beta = s[1] / (double)G->n;
		G->delta = s[2] / (double)G->n;
		G->omega = s[3] / (double)G->n;
	}
}

static int collect_runs(pmm_plot_table *t, struct fit *f, pmm_plot_fit_info *info, pmm_error *err)
{
	struct columns c;
	int st = find_columns(t, f, &c, err);
	if (st != PMM_OK)
		return st;
	f->run = calloc(t->nrow ? t->nrow : 1, sizeof *f->run);
	f->group = calloc(t->nrow ? t->nrow : 1, sizeof *f->group);
	unsigned char *astern = calloc(t->nrow ? t->nrow : 1, 1);
	if (!f->run || !f->group || !astern) {
		free(astern);
		return pmm_error_set(err, PMM_ENOMEM, t->path, 0, 0, "out of memory");
	}
	if ((st = astern_rows(t, &c, astern, err)) != PMM_OK) {
		free(astern);
		return st;
	}
	for (size_t i = 0; i < t->nrow; i++) {
		const char *mode = pmm_plot_table_text(t, i, c.mode);
		if (!mode[0] || (mode[0] != f->k->mode && !strchr(f->k->also, mode[0])) || mode[1])
			continue;
		if (!f->o->include_flagged && strcmp(pmm_plot_table_text(t, i, c.flags), "ok")) {
			info->runs_flagged++;
			continue;
		}
		if (astern[i]) {
			info->runs_astern++;
			continue;
		}
		struct run *r = &f->run[f->nrun];
		take_run(&c, t, i, f, r);
		if (!keep_run(f, r, info))
			continue;
		r->group = find_group(f, r);
		f->group[r->group].n++;
		f->nrun++;
	}
	free(astern);
	group_means(f);
	/* family labels when a steady figure draws another mode's runs beside
	 * its own, or when its x axis is the yaw rate (beta and delta vary
	 * with it) */
	for (size_t g = 0; !f->k->dynamic && g < f->ngroup; g++)
		f->families |= f->group[g].mode != f->k->mode;
	f->families |= !f->k->dynamic && pmm_mode_find(f->k->mode)->varied == PMM_VARIED_YAW_RATE;
	info->runs_used = f->nrun;
	info->series_groups = f->ngroup;
	if (!f->nrun)
		return pmm_error_set(err, PMM_EDATA, t->path, 0, 0,
				     "no usable runs of mode %c (%s)%s", f->k->mode, f->k->title,
				     info->runs_astern && !info->runs_flagged && !info->runs_filtered
					     ? ": all have the propeller astern (the astern block, fitted by pmm fit "
					       "--all, is not on these curves)"
				     : info->runs_flagged || info->runs_filtered || info->runs_astern
					     ? ": all were flagged, filtered out (see --eta, --beta, --include-flagged) "
					       "or of the astern block"
					     : "");
	return PMM_OK;
}

/* ---- the model ---- */

/* The model condition of group G: the ahead condition of its h/T and Fn
 * (within 0.05); else, for a speed series pooled into one condition
 * through eta (docs/campaign-format.md, "Test conditions"), the one ahead
 * condition of its depth whose tested eta range holds the group's eta. */
static int group_condition(const pmm_model *m, const struct group *G, size_t *idx)
{
	if (pmm_model_find(m, G->h_T, G->Fn, PMM_REGIME_AHEAD, 0.05, idx) == PMM_OK)
		return PMM_OK;
	size_t n = 0;
	const pmm_condition *c;
	for (size_t i = 0; (c = pmm_model_condition(m, i)) != NULL; i++) {
		const pmm_range *eta = &c->range[PMM_RANGE_ETA];
		if (c->regime == PMM_REGIME_AHEAD && fabs(c->h_T - G->h_T) < 0.005 && eta->lo <= G->eta &&
		    G->eta <= eta->hi && n++ == 0)
			*idx = i;
	}
	return n == 1 ? PMM_OK : PMM_ENOTFOUND;
}

static int attach_models(struct fit *f, const pmm_model *m, pmm_plot_fit_info *info)
{
	for (size_t g = 0; g < f->ngroup; g++) {
		struct group *G = &f->group[g];
		size_t idx;
		if (!m || group_condition(m, G, &idx) != PMM_OK) {
			if (info->no_model++ == 0)
				info->no_model_h_T = G->h_T;
			continue;
		}
		int st = pmm_model_compile(m, idx, PMM_MODEL_NO_OVERLAY, &G->model);
		if (st != PMM_OK)
			return st;
		pmm_model_compiled_mass(G->model, G->mass);
	}
	return PMM_OK;
}

/* The rigid-body forces (prime system, L = U = 1) for forces that include
 * the model's inertia: measured = hydrodynamic - rigid body. */
static void rigid_body(const double mass[PMM_MASS_COUNT], const pmm_kin *k, double rb[PMM_EQ_COUNT])
{
	const double m = mass[PMM_MASS_M], iz = mass[PMM_MASS_IZ], xg = mass[PMM_MASS_XG];
	rb[PMM_EQ_X] = m * (k->ud - k->v * k->r - xg * k->r * k->r);
	rb[PMM_EQ_Y] = m * (k->vd + k->u * k->r + xg * k->rd);
	rb[PMM_EQ_N] = iz * k->rd + m * xg * (k->vd + k->u * k->r);
}

static void forces_at(const struct group *G, const pmm_kin *k, double delta, double eta, int included,
		      double f[PMM_EQ_COUNT])
{
	pmm_state s = {k->u - 1.0, k->v, k->r, delta, eta, k->ud, k->vd, k->rd};
	pmm_model_eval(G->model, &s, f);
	if (included) {
		double rb[PMM_EQ_COUNT];
		rigid_body(G->mass, k, rb);
		for (int e = 0; e < PMM_EQ_COUNT; e++)
			f[e] -= rb[e];
	}
}

static void one_harmonic(pmm_fourier *f, double omega, double c0, double a1, double b1)
{
	memset(f, 0, sizeof *f);
	f->K = 1;
	f->omega = omega;
	f->c0 = c0;
	f->a[1] = a1;
	f->b[1] = b1;
}

/* The heading of a pure-yaw run: tangent to the sway path y0' = z U cos wt
 * (plus the drift), psi = beta + atan(z cos wt), as the mechanism steers
 * it; z is chosen so that the first harmonic of psi - beta is psia (what
 * the analysis measured). Newton on the quadrature of that harmonic. */
static double tangent_z(double psia)
{
	double z = tan(psia);
	for (int it = 0; it < 30; it++) {
		double f = 0, df = 0;
		for (int j = 0; j < CYCLE_POINTS; j++) {
			double c = cos(2 * M_PI * j / CYCLE_POINTS);
			f += atan(z * c) * c;
			df += c * c / (1 + z * z * c * c);
		}
		f = 2 * f / CYCLE_POINTS - psia;
		df = 2 * df / CYCLE_POINTS;
		double step = f / df;
		z -= step;
		if (fabs(step) <= 1e-15 * fmax(1, fabs(z)))
			break;
	}
	return z;
}

/* One cycle of a run in the prime system (L = U = 1), with the analysis'
 * time origin: sway y0 = y0a sin wt; yaw with the heading tangent to the
 * path, psi - beta a cosine-phased wave; surge U = 1 + u'a cos wt. */
struct cycle {
	int tangent;   /* yaw: kinematics from z, not from the motion */
	double z, omega, beta;
	pmm_motion m;
};

static void build_cycle(const struct kind_def *k, int q, double amp, double omega, double beta,
			struct cycle *c)
{
	memset(c, 0, sizeof *c);
	double a = q == 1 ? amp / omega : amp; /* the velocity amplitude */
	c->omega = omega;
	c->beta = beta;
	c->m.yaw_const = beta;
	c->m.speed_const = 1.0;
	const unsigned mo = pmm_mode_motion(k->mode);
	if (mo == PMM_MOTION_SWAY) {
		c->m.has_sway = 1;
		one_harmonic(&c->m.sway, omega, 0, 0, a / omega);
	} else if (mo == PMM_MOTION_YAW) {
		c->tangent = 1;
		c->z = tangent_z(a / omega);
	} else {
		c->m.has_speed = 1;
		one_harmonic(&c->m.speed, omega, 1.0, a, 0);
	}
}

/* Ship-axis kinematics of the tangent heading (derivatives of atan z). */
static void tangent_kin(const struct cycle *c, double t, pmm_kin *k)
{
	const double w = c->omega, ph = w * t;
	const double yd = c->z * cos(ph), ydd = -c->z * w * sin(ph), yddd = -c->z * w * w * cos(ph);
	const double g = 1.0 / (1.0 + yd * yd);
	const double psi = c->beta + atan(yd), r = ydd * g, rd = yddd * g - 2 * yd * ydd * ydd * g * g;
	const double cs = cos(psi), sn = sin(psi);
	k->psi = psi;
	k->u = cs + yd * sn;
	k->v = -sn + yd * cs;
	k->r = r;
	k->ud = -sn * r + ydd * sn + yd * cs * r;
	k->vd = -cs * r + ydd * cs - yd * sn * r;
	k->rd = rd;
}

static void cycle_kin(const struct cycle *c, double t, pmm_kin *k)
{
	if (c->tangent)
		tangent_kin(c, t, k);
	else
		pmm_kinematics_at(&c->m, t, k);
}

/* The component q of the model's force over the cycle, for every equation. */
static void cycle_component(const struct group *G, const struct kind_def *k, int q, const struct cycle *c,
			    double delta, double eta, int included, double out[PMM_EQ_COUNT])
{
	double cs[PMM_EQ_COUNT] = {0}, sn[PMM_EQ_COUNT] = {0};
	const double T = 2 * M_PI / c->omega;
	for (int j = 0; j < CYCLE_POINTS; j++) {
		double ph = 2 * M_PI * j / CYCLE_POINTS, f[PMM_EQ_COUNT];
		pmm_kin kin;
		cycle_kin(c, T * j / CYCLE_POINTS, &kin);
		forces_at(G, &kin, delta, eta, included, f);
		for (int e = 0; e < PMM_EQ_COUNT; e++) {
			cs[e] += f[e] * cos(ph);
			sn[e] += f[e] * sin(ph);
		}
	}
	for (int e = 0; e < PMM_EQ_COUNT; e++) {
		double a = 2.0 * cs[e] / CYCLE_POINTS, b = 2.0 * sn[e] / CYCLE_POINTS;
		/* sway, surge: F = A cos + B sin, in = B, out = A; yaw: F = A sin + B cos */
		double in = k->yaw_phase ? a : b, outp = k->yaw_phase ? b : a;
		out[e] = q == 0 ? outp : in;
	}
}

/* The model's value of quantity q at abscissa x for a run of group G with
 * the given state; every equation. */
static void model_value(const struct fit *f, const struct group *G, int q, double x, double omega,
			double beta, double delta, double eta, int included, double out[PMM_EQ_COUNT])
{
	const struct kind_def *k = f->k;
	if (!k->dynamic) {
		const pmm_mode_varied var = pmm_mode_find(k->mode)->varied;
		double b = var == PMM_VARIED_DRIFT ? x * DEG : beta * DEG;
		double d = var == PMM_VARIED_RUDDER ? x * DEG : delta * DEG;
		/* a steady turn (H): r' on the x axis, and its centripetal inertia */
		const int turn = var == PMM_VARIED_YAW_RATE;
		pmm_kin kin = {cos(b), -sin(b), turn ? x : 0, 0, 0, 0, b};
		forces_at(G, &kin, d, eta, turn && included, out);
		return;
	}
	struct cycle c;
	build_cycle(k, q, x, omega, beta * DEG, &c);
	cycle_component(G, k, q, &c, delta * DEG, eta, included, out);
}

/* ---- the figure ---- */

struct layout {
	int rows, cols;
	int value_panel[PMM_EQ_COUNT][NQ], resid_panel[PMM_EQ_COUNT][NQ];
};

static void plan_layout(const struct fit *f, int residuals, struct layout *L)
{
	int per = residuals ? 2 : 1, e_i = 0;
	if (!f->k->dynamic) {
		L->cols = f->neq;
		L->rows = per;
	} else {
		L->cols = f->k->nq;
		L->rows = per * f->neq;
	}
	for (int e = 0; e < PMM_EQ_COUNT; e++) {
		for (int q = 0; q < NQ; q++)
			L->value_panel[e][q] = L->resid_panel[e][q] = -1;
		if (!(f->eqs & EQ_BIT(e)))
			continue;
		for (int q = 0; q < f->k->nq; q++) {
			int row = f->k->dynamic ? per * e_i : 0, col = f->k->dynamic ? q : e_i;
			L->value_panel[e][q] = row * L->cols + col;
			if (residuals)
				L->resid_panel[e][q] = (row + 1) * L->cols + col;
		}
		e_i++;
	}
}

static int set_panel_axes(pmm_plot *p, const struct fit *f, const struct layout *L, int e, int q)
{
	char yl[64], ti[96], rl[64];
	const struct kind_def *k = f->k;
	if (k->dynamic) {
		snprintf(yl, sizeof yl, "%c'%s [-]", eq_letter[e], k->part[q]);
		snprintf(ti, sizeof ti, "%c' %s component", eq_letter[e], k->qtitle[q]);
	} else {
		snprintf(yl, sizeof yl, "%c' [-]", eq_letter[e]);
		snprintf(ti, sizeof ti, "%c' %s", eq_letter[e], k->qtitle[q]);
	}
	snprintf(rl, sizeof rl, "%c' residual [-]", eq_letter[e]);
	pmm_plot_axes a;
	pmm_plot_axes_default(&a);
	a.xlabel = k->xlabel[q];
	a.ylabel = yl;
	a.title = ti;
	a.zero_line = 1;
	a.legend = L->value_panel[e][q] == 0 ? PMM_PLOT_LEGEND_AUTO : PMM_PLOT_LEGEND_NONE;
	int st = pmm_plot_set_axes(p, L->value_panel[e][q], &a);
	if (st == PMM_OK && L->resid_panel[e][q] >= 0) {
		a.ylabel = rl;
		a.title = NULL;
		a.legend = PMM_PLOT_LEGEND_NONE;
		st = pmm_plot_set_axes(p, L->resid_panel[e][q], &a);
	}
	return st;
}

static void group_label(const struct fit *f, const struct group *G, char *buf, size_t size)
{
	int n = snprintf(buf, size, "h/T %.3g", G->h_T);
	if (!f->k->dynamic && isnan(f->o->eta) && n > 0 && (size_t)n < size)
		n += snprintf(buf + n, size - (size_t)n, ", η %.3g", G->eta);
	if (f->k->dynamic && isnan(f->o->beta) && n > 0 && (size_t)n < size)
		n += snprintf(buf + n, size - (size_t)n, ", β %.3g°", G->beta);
	if (f->families && n > 0 && (size_t)n < size) {
		const pmm_mode_varied x = pmm_mode_find(f->k->mode)->varied;
		n += snprintf(buf + n, size - (size_t)n, ", %c", G->mode);
		if (x != PMM_VARIED_DRIFT && n > 0 && (size_t)n < size)
			n += snprintf(buf + n, size - (size_t)n, " β %.3g°", fabs(G->beta) < 5e-4 ? 0.0 : G->beta);
		if (x != PMM_VARIED_RUDDER && n > 0 && (size_t)n < size)
			n += snprintf(buf + n, size - (size_t)n, " δ %.3g°", fabs(G->delta) < 5e-4 ? 0.0 : G->delta);
	}
	if (!G->model && n > 0 && (size_t)n < size)
		snprintf(buf + n, size - (size_t)n, " (no model)");
}

/* The test points, their residuals, and the x range of one group. */
static int group_points(const struct fit *f, size_t g, int e, int q, double *x, double *y, double *res,
			size_t *n)
{
	const struct group *G = &f->group[g];
	*n = 0;
	for (size_t i = 0; i < f->nrun; i++) {
		const struct run *r = &f->run[i];
		if (r->group != g || !isfinite(r->x[q]) || !isfinite(r->y[e][q]))
			continue;
		x[*n] = r->x[q];
		y[*n] = r->y[e][q];
		res[*n] = NAN;
		if (G->model) {
			double mv[PMM_EQ_COUNT];
			model_value(f, G, q, r->x[q], r->omega, r->beta, r->delta, r->eta, r->included, mv);
			res[*n] = r->y[e][q] - mv[e];
		}
		(*n)++;
	}
	return PMM_OK;
}

static int group_curve(const struct fit *f, const struct group *G, int e, int q, const double *x, size_t n,
		       double *cx, double *cy, int ns)
{
	double lo = INFINITY, hi = -INFINITY;
	for (size_t i = 0; i < n; i++) {
		lo = fmin(lo, x[i]);
		hi = fmax(hi, x[i]);
	}
	if (f->k->dynamic)
		lo = 0.0; /* amplitudes: the curve starts at rest */
	if (!(hi > lo))
		hi = lo + 1.0;
	for (int j = 0; j < ns; j++) {
		double mv[PMM_EQ_COUNT];
		cx[j] = lo + (hi - lo) * j / (ns - 1);
		model_value(f, G, q, cx[j], G->omega, G->beta, G->delta, G->eta, G->included, mv);
		cy[j] = mv[e];
	}
	return PMM_OK;
}

static int add_group(pmm_plot *p, const struct fit *f, const struct layout *L, size_t g, int e, int q,
		     double *buf)
{
	const struct group *G = &f->group[g];
	const size_t n = f->nrun, ns = (size_t)f->o->samples;
	double *x = buf, *y = x + n, *res = y + n, *cx = res + n, *cy = cx + ns;
	size_t np;
	char label[96];
	group_label(f, G, label, sizeof label);
	group_points(f, g, e, q, x, y, res, &np);
	if (!np)
		return PMM_OK;
	int st = PMM_OK, style = (int)g;
	if (G->model) {
		group_curve(f, G, e, q, x, np, cx, cy, (int)ns);
		st = pmm_plot_add_series(p, L->value_panel[e][q], label, cx, cy, ns, PMM_PLOT_LINE, style);
		if (st == PMM_OK && L->resid_panel[e][q] >= 0)
			st = pmm_plot_add_series(p, L->resid_panel[e][q], NULL, x, res, np, PMM_PLOT_MARKERS,
						 style);
	}
	if (st == PMM_OK)
		st = pmm_plot_add_series(p, L->value_panel[e][q], label, x, y, np, PMM_PLOT_MARKERS, style);
	return st;
}

static int figure_title(pmm_plot *p, const struct fit *f)
{
	char t[256], cond[48] = "";
	if (!f->k->dynamic && !isnan(f->o->eta))
		snprintf(cond, sizeof cond, " at η = %.3g", f->o->eta);
	if (f->k->dynamic && !isnan(f->o->beta))
		snprintf(cond, sizeof cond, " at β = %.3g°", f->o->beta);
	snprintf(t, sizeof t, "%c%s%s: lines model, markers tests", f->k->title[0] - 'a' + 'A',
		 f->k->title + 1, cond);
	return pmm_plot_set_title(p, t);
}

static int build_figure(const struct fit *f, pmm_plot **out)
{
	struct layout L;
	plan_layout(f, f->o->residuals, &L);
	pmm_plot *p = pmm_plot_new(L.rows, L.cols);
	size_t ns = (size_t)f->o->samples;
	double *buf = malloc((3 * f->nrun + 2 * ns) * sizeof *buf);
	int st = p && buf ? PMM_OK : PMM_ENOMEM;
	double wsum = L.rows;
	for (int r = 0; st == PMM_OK && f->o->residuals && r < L.rows; r += 2) {
		st = pmm_plot_set_row_weight(p, r + 1, 0.7);
		wsum -= 0.3;
	}
	/* taller figures for more rows, so that residual panels stay readable */
	if (st == PMM_OK && wsum > 2)
		st = pmm_plot_set_size(p, PMM_PLOT_DEFAULT_WIDTH, (int)fmin(2400, 430 * wsum));
	if (st == PMM_OK)
		st = figure_title(p, f);
	for (int e = 0; st == PMM_OK && e < PMM_EQ_COUNT; e++)
		for (int q = 0; st == PMM_OK && (f->eqs & EQ_BIT(e)) && q < f->k->nq; q++) {
			st = set_panel_axes(p, f, &L, e, q);
			for (size_t g = 0; st == PMM_OK && g < f->ngroup; g++)
				st = add_group(p, f, &L, g, e, q, buf);
		}
	free(buf);
	if (st != PMM_OK) {
		pmm_plot_free(p);
		return st;
	}
	*out = p;
	return PMM_OK;
}

static int count_bits(unsigned v)
{
	int n = 0;
	for (; v; v >>= 1)
		n += v & 1u;
	return n;
}

static int check_opts(const pmm_plot_fit_opts *o)
{
	return o && o->kind >= 0 && o->kind < PMM_PLOT_FIT_KIND_COUNT && !(o->equations & ~XYN) &&
	       o->samples >= 2 && o->samples <= 10000 && (isnan(o->eta) || isfinite(o->eta)) &&
	       (isnan(o->beta) || isfinite(o->beta));
}

int pmm_plot_fit(const char *path, const pmm_model *model, const pmm_plot_fit_opts *o,
		 pmm_plot **out, pmm_plot_fit_info *info, pmm_error *err)
{
	if (!path || !out || !check_opts(o))
		return pmm_error_set(err, PMM_EINVAL, path, 0, 0, "bad arguments to pmm_plot_fit");
	*out = NULL;
	pmm_plot_fit_info dummy;
	if (!info)
		info = &dummy;
	memset(info, 0, sizeof *info);
	struct fit f = {&kinds[o->kind], o, 0, NULL, 0, NULL, 0, o->equations ? o->equations : kinds[o->kind].eqs, 0};
	f.neq = count_bits(f.eqs);
	pmm_plot_table *t;
	int st = pmm_plot_table_read(path, &t, err);
	if (st != PMM_OK)
		return st;
	st = collect_runs(t, &f, info, err);
	if (st == PMM_OK && (st = attach_models(&f, model, info)) != PMM_OK)
		pmm_error_set(err, st, path, 0, 0, "cannot compile the model: %s", pmm_error_string(st));
	if (st == PMM_OK && (st = build_figure(&f, out)) != PMM_OK)
		pmm_error_set(err, st, path, 0, 0, "cannot build the figure: %s", pmm_error_string(st));
	for (size_t g = 0; f.group && g < f.ngroup; g++)
		pmm_model_compiled_free(f.group[g].model);
	free(f.group);
	free(f.run);
	pmm_plot_table_free(t);
	return st;
}
