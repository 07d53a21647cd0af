/* gen_simman: writes the simman-like captive campaign (testdata/simman-like/)
 * from its known model, through libpmm's public API only.
 *
 *     gen_simman MODEL OUTDIR
 *
 * MODEL is testdata/simman-like/true-model.csv. OUTDIR receives
 * campaign.ini, runs.csv, logs/<id>.csv and tolerances.csv. The output is a
 * function of the model and the seeds below only: the same model gives the
 * same bytes (tests/simman_data.sh regenerates and compares).
 *
 * The campaign: a SIMMAN-style series of steady captive tests at one
 * propeller rate n0 (testdata/simman-like/README.md): static drift (A),
 * static rudder (B) at six carriage speeds, drift and rudder (G), a rotating
 * arm at four radii with drift (H), repeats, +-0.5 % speed scatter, runs as
 * logs and as rows of a steady-force table (SPEC-14).
 *
 * The physics of one run, in SI, ship axes (docs/harmonics.md):
 *   carriage speed U = U_nominal (1 + e), e uniform in +-0.5 %;
 *   u = U cos beta, v = -U sin beta, r = U / radius (0 but in H);
 *   eta = (n/n0)(U0/U), n the propeller rate held near n0;
 *   the model's X', Y', N' (pmm_model_eval) at v' = -sin beta, r' = r L/U,
 *   delta, eta, u = 0, times 1/2 rho U^2 L^2 (L^3 for N);
 *   the logged force is that less the rigid-body force (pmm_kinematics_rigid_body at
 *   the steady state: -m v r - m xG r^2, m u r, m xG u r), since the
 *   campaign says forces_include_inertia = yes;
 *   plus a per-run offset and white noise per sample.
 *
 * tolerances.csv: a Monte Carlo of the same measurement model (2000
 * campaigns, each run's means drawn from their exact distribution) fitted
 * by ordinary least squares on the determined terms. Per term: the true
 * value, the mean and standard deviation of the estimates, the tolerance
 * (4 standard deviations) and the expected t ratio. Two fits: `full` (every
 * run, the model's terms) and `static-U0` (the logged static drift and
 * rudder runs at U0 only, as today's pmm fits them with eta = 1 nominal,
 * whose terms are the model's at eta = 1: Y'd + Y'd eta and so on). */
#define _POSIX_C_SOURCE 200809L
#include <pmm/kinematics.h>
#include <pmm/model.h>
#include <pmm/regress.h>
#include <pmm/term.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "noise.h"

#define DEG (M_PI / 180.0)

/* ---- the campaign's fixed settings ---- */
static const double N0 = 10.4;          /* propeller rate at eta = 1 on the approach, rps */
static const double H_T = 10.0;         /* deep water */
static const double RATE = 20.0;        /* samples per second */
static const int SAMPLES = 600;         /* 30 s */
static const int SKIP = 60;             /* the first 10 % (pmm's steady_skip default) */
static const double SPEED_SCATTER = 0.005; /* +- relative, uniform */
static const unsigned long SEED = 20081014UL;
static const unsigned long MC_SEED = 19790614UL;
static const int MC_REPEATS = 2000;
static const double TOL_SD = 4.0;       /* tolerance = 4 Monte Carlo standard deviations */
static const double REQUIRED_T = 10.0;  /* expected t above this: the fit must keep the term */

/* noise, SI: per sample, and per run (set-up, zero drift) */
static const double SD_U = 0.002, SD_PSI = 0.02 * DEG, SD_DELTA = 0.05 * DEG, SD_N = 0.02,
		    SD_R = 0.02 * DEG;
static const double SD_F[3] = {1.5, 3.0, 6.0};        /* X N, Y N, N N m per sample */
static const double BIAS_F[3] = {0.3, 0.6, 1.5};      /* per-run offsets */
static const double SET_DRIFT = 0.03 * DEG, SET_RUDDER = 0.1 * DEG, SET_N = 0.001;

/* ---- the plan ---- */
typedef struct plan_run {
	char id[16];
	char mode;           /* A, B, G, H */
	int table;           /* 1: a row of the steady-force table, 0: a log */
	double speed_ratio;  /* nominal U / U0 */
	double drift, rudder; /* nominal, deg */
	double radius;       /* m, + centre to starboard; 0 without */
	const char *repeat;  /* marked repeat group, or NULL */
	char note[96];
} plan_run;

#define PLAN_MAX 160

typedef struct plan {
	plan_run run[PLAN_MAX];
	size_t n;
	int count[4]; /* per mode, for the ids */
	double lpp;   /* m, for the notes' r' */
} plan;

static plan_run *add(plan *p, char mode, int table, double ratio, double drift, double rudder,
		     double radius, const char *repeat)
{
	if (p->n == PLAN_MAX) {
		fprintf(stderr, "gen_simman: more than %d runs planned\n", PLAN_MAX);
		exit(1);
	}
	plan_run *r = &p->run[p->n++];
	int k = mode == 'A' ? 0 : mode == 'B' ? 1 : mode == 'G' ? 2 : 3;
	snprintf(r->id, sizeof r->id, "%c%02d", mode, ++p->count[k]);
	r->mode = mode;
	r->table = table;
	r->speed_ratio = ratio;
	r->drift = drift;
	r->rudder = rudder;
	r->radius = radius;
	r->repeat = repeat;
	const char *what = mode == 'A' ? "static drift" : mode == 'B' ? "static rudder"
			   : mode == 'G' ? "drift and rudder" : "rotating arm";
	if (mode == 'H')
		snprintf(r->note, sizeof r->note, "%s radius %g m (r' %.4f) drift %g deg", what, radius,
			 p->lpp / radius, drift);
	else if (mode == 'B')
		snprintf(r->note, sizeof r->note, "%s %g deg at %.2f U0", what, rudder, ratio);
	else if (mode == 'A')
		snprintf(r->note, sizeof r->note, "%s %g deg", what, drift);
	else
		snprintf(r->note, sizeof r->note, "%s: drift %g deg rudder %g deg", what, drift, rudder);
	return r;
}

static void plan_build(plan *p, double lpp)
{
	memset(p, 0, sizeof *p);
	p->lpp = lpp;
	/* A: static drift to +-30 deg at U0; some angles as table rows; the
	 * zero-drift point three times (marked), 8 deg twice (unmarked) */
	static const double a_log[] = {-30, -20, -12, -8, -4, -2, 0, 2, 4, 8, 12, 20, 30};
	static const double a_tab[] = {-24, -16, 16, 24};
	for (size_t i = 0; i < sizeof a_log / sizeof *a_log; i++)
		add(p, 'A', 0, 1.0, a_log[i], 0, 0, a_log[i] == 0 ? "A-zero" : NULL);
	for (size_t i = 0; i < sizeof a_tab / sizeof *a_tab; i++)
		add(p, 'A', 1, 1.0, a_tab[i], 0, 0, NULL);
	add(p, 'A', 0, 1.0, 0, 0, 0, "A-zero");
	add(p, 'A', 0, 1.0, 0, 0, 0, "A-zero");
	add(p, 'A', 0, 1.0, 8, 0, 0, NULL);
	/* B: static rudder at six speeds, constant n0: logs at U0, tables at
	 * the other speeds; 10 deg at U0 twice (unmarked) */
	static const double b_log[] = {-35, -25, -15, -10, -5, 0, 5, 10, 15, 25, 35};
	static const double b_tab[] = {-35, -20, -10, 0, 10, 20, 35};
	static const double b_speed[] = {0.6, 0.7, 0.8, 0.9, 1.1};
	for (size_t i = 0; i < sizeof b_log / sizeof *b_log; i++)
		add(p, 'B', 0, 1.0, 0, b_log[i], 0, NULL);
	add(p, 'B', 0, 1.0, 0, 10, 0, NULL);
	for (size_t s = 0; s < sizeof b_speed / sizeof *b_speed; s++)
		for (size_t i = 0; i < sizeof b_tab / sizeof *b_tab; i++)
			add(p, 'B', 1, b_speed[s], 0, b_tab[i], 0, NULL);
	/* G: drift and rudder at U0; two logs, the rest table rows; one point
	 * three times (marked) */
	static const double g_drift[] = {-16, -8, 8, 16};
	static const double g_rudder[] = {-30, -15, 15, 30};
	for (size_t i = 0; i < 4; i++)
		for (size_t j = 0; j < 4; j++) {
			double b = g_drift[i], d = g_rudder[j];
			int log = (b == 8 && d == -15) || (b == -16 && d == 30);
			add(p, 'G', !log, 1.0, b, d, 0, b == -8 && d == 15 ? "G-8/15" : NULL);
		}
	add(p, 'G', 1, 1.0, -8, 15, 0, "G-8/15");
	add(p, 'G', 1, 1.0, -8, 15, 0, "G-8/15");
	/* H: rotating arm at four radii (centre to starboard), drift -4 to 12
	 * deg; the 15.5 m radius logged, the rest table rows; one point three
	 * times (marked) */
	static const double h_radius[] = {35, 23, 15.5, 11.5};
	static const double h_drift[] = {-4, 0, 4, 8, 12};
	for (size_t i = 0; i < 4; i++)
		for (size_t j = 0; j < 5; j++) {
			double R = h_radius[i], b = h_drift[j];
			add(p, 'H', R != 15.5, 1.0, b, 0, R, R == 23 && b == 4 ? "H-23/4" : NULL);
		}
	add(p, 'H', 1, 1.0, 4, 0, 23, "H-23/4");
	add(p, 'H', 1, 1.0, 4, 0, 23, "H-23/4");
}

/* ---- one run ---- */
typedef struct gen {
	const pmm_model_compiled *model;
	pmm_ship ship;
	double U0;
} gen;

/* What the analysis sees of a run: means over the steady window (SI) */
typedef struct meas {
	double U, beta, delta, n, r; /* m/s, rad, rad, rps, rad/s */
	double F[3], sd[3];          /* logged forces (inertia included), N, N m */
	int samples;
} meas;

static double uniform_pm(unsigned long *state)
{
	/* a uniform deviate in (-1, 1) from a normal one, by its distribution */
	return erfc(-test_gauss(state) / M_SQRT2) - 1.0;
}

static double qdyn(const gen *g, double U) { return 0.5 * g->ship.rho * U * U * g->ship.lpp * g->ship.lpp; }

/* The prime state of a steady run: v' = -sin beta, r' = r L/U, delta,
 * eta; u = 0 and no accelerations. */
static void steady_state(const gen *g, double U, double beta, double delta, double eta, double r,
			 pmm_state *s)
{
	memset(s, 0, sizeof *s);
	s->v = -sin(beta);
	s->r = r * g->ship.lpp / U;
	s->d = delta;
	s->n = eta;
}

/* The rigid-body force of a steady state (SI): u = U cos beta,
 * v = -U sin beta, yaw rate r, no accelerations. */
static void rigid_steady(const gen *g, double U, double beta, double r, double rb[3])
{
	pmm_kin k = {0};
	k.u = U * cos(beta);
	k.v = -U * sin(beta);
	k.r = r;
	pmm_kinematics_rigid_body(&g->ship, &k, &rb[0], &rb[1], &rb[2]);
}

/* The hydrodynamic force less the rigid-body force at a steady state (SI). */
static void steady_force(const gen *g, double U, double beta, double delta, double n, double r,
			 double F[3])
{
	const double L = g->ship.lpp;
	pmm_state s;
	steady_state(g, U, beta, delta, (n / N0) * (g->U0 / U), r, &s);
	double f[PMM_EQ_COUNT];
	pmm_model_eval(g->model, &s, f);
	double rb[3];
	rigid_steady(g, U, beta, r, rb);
	const double q = qdyn(g, U);
	F[0] = f[PMM_EQ_X] * q - rb[0];
	F[1] = f[PMM_EQ_Y] * q - rb[1];
	F[2] = f[PMM_EQ_N] * q * L - rb[2];
}

/* How a run is simulated: its samples, written to a log or not, and
 * measured over the steady window as the analysis does; or only the window
 * means, drawn from their exact distribution (the Monte Carlo). */
enum sim_kind { SIM_SAMPLES, SIM_MEANS };

/* Simulates run p from the generator state seed. With SIM_SAMPLES, log
 * (may be NULL) receives the samples as logged, and m their means. In a
 * rotating-arm run the drift is the arm's setting, exact. */
static void run_simulate(const gen *g, const plan_run *p, unsigned long seed, int kind, FILE *log,
			 meas *m)
{
	unsigned long st = seed;
	const int arm = p->mode == 'H';
	const double U = g->U0 * p->speed_ratio * (1.0 + SPEED_SCATTER * uniform_pm(&st));
	const double set_drift = SET_DRIFT * test_gauss(&st);
	const double beta = p->drift * DEG + (arm ? 0.0 : set_drift);
	const double delta = p->rudder * DEG + SET_RUDDER * test_gauss(&st);
	const double n = N0 * (1.0 + SET_N * test_gauss(&st));
	const double r = arm ? U / p->radius : 0.0;
	double F[3];
	steady_force(g, U, beta, delta, n, r, F);
	for (int e = 0; e < 3; e++)
		F[e] += BIAS_F[e] * test_gauss(&st);
	const int nw = SAMPLES - SKIP;
	m->samples = nw;
	m->beta = beta;
	if (kind == SIM_MEANS) {
		const double k = 1.0 / sqrt((double)nw);
		m->U = U + SD_U * k * test_gauss(&st);
		if (!arm)
			m->beta = beta + SD_PSI * k * test_gauss(&st);
		m->delta = delta + SD_DELTA * k * test_gauss(&st);
		m->n = n + SD_N * k * test_gauss(&st);
		m->r = arm ? r + SD_R * k * test_gauss(&st) : 0.0;
		for (int e = 0; e < 3; e++) {
			m->F[e] = F[e] + SD_F[e] * k * test_gauss(&st);
			m->sd[e] = SD_F[e];
		}
		return;
	}
	double sum[7] = {0}, sum2[3] = {0};
	for (int i = 0; i < SAMPLES; i++) {
		/* U, psi (deg) or r (deg/s), delta (deg), n, X, Y, N */
		double x[7];
		x[0] = U + SD_U * test_gauss(&st);
		x[1] = arm ? (r + SD_R * test_gauss(&st)) / DEG : (beta + SD_PSI * test_gauss(&st)) / DEG;
		x[2] = (delta + SD_DELTA * test_gauss(&st)) / DEG;
		x[3] = n + SD_N * test_gauss(&st);
		for (int e = 0; e < 3; e++)
			x[4 + e] = F[e] + SD_F[e] * test_gauss(&st);
		/* the values as logged, and measured as logged */
		char line[160];
		snprintf(line, sizeof line, "%.2f,%.5f,%.4f,%.3f,%.3f,%.2f,%.2f,%.2f", i / RATE, x[0],
			 x[1], x[2], x[3], x[4], x[5], x[6]);
		if (log)
			fprintf(log, "%s\n", line);
		if (i < SKIP)
			continue;
		if (sscanf(line, "%*f,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &x[0], &x[1], &x[2], &x[3], &x[4],
			   &x[5], &x[6]) != 7) {
			fprintf(stderr, "gen_simman: cannot read back the line '%s'\n", line);
			exit(1);
		}
		for (int c = 0; c < 7; c++)
			sum[c] += x[c];
		for (int e = 0; e < 3; e++)
			sum2[e] += x[4 + e] * x[4 + e];
	}
	m->U = sum[0] / nw;
	m->r = arm ? sum[1] / nw * DEG : 0.0;
	if (!arm)
		m->beta = sum[1] / nw * DEG;
	m->delta = sum[2] / nw * DEG;
	m->n = sum[3] / nw;
	for (int e = 0; e < 3; e++) {
		m->F[e] = sum[4 + e] / nw;
		const double var = (sum2[e] - nw * m->F[e] * m->F[e]) / (nw - 1);
		m->sd[e] = var > 0 ? sqrt(var) : 0.0;
	}
}

/* ---- writing ---- */
static FILE *open_out(const char *dir, const char *name)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", dir, name);
	FILE *f = fopen(path, "w");
	if (!f) {
		fprintf(stderr, "gen_simman: cannot write %s: %s\n", path, strerror(errno));
		exit(1);
	}
	return f;
}

static void close_out(FILE *f, const char *name)
{
	if (ferror(f) | fclose(f)) {
		fprintf(stderr, "gen_simman: write error on %s\n", name);
		exit(1);
	}
}

/* The generator state of run i of campaign base: mixed by SplitMix64's
 * finaliser, so that neighbouring runs and campaigns get unrelated streams
 * (the LCG's streams from nearby states are correlated). */
static unsigned long run_seed(unsigned long base, size_t i)
{
	unsigned long long z = (unsigned long long)base * 0x9E3779B97F4A7C15ULL + (unsigned long long)i + 1;
	for (int k = 0; k < 2; k++) {
		z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
		z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
		z ^= z >> 31;
		z += 0x9E3779B97F4A7C15ULL;
	}
	return (unsigned long)z;
}

static void write_campaign(const char *dir, const gen *g)
{
	FILE *f = open_out(dir, "campaign.ini");
	fprintf(f,
		"# The simman-like captive campaign: generated by tests/gen_simman.c from true-model.csv\n"
		"# (README.md says how). Regenerate, do not edit.\n"
		"# Noise per sample (SI): speed %g m/s, yaw %g deg, rudder %g deg, propeller %g rps,\n"
		"# yaw rate %g deg/s, X %g N, Y %g N, N %g N m; per run: force offsets %g N, %g N, %g N m,\n"
		"# drift setting %g deg, rudder setting %g deg, propeller rate %g %%; carriage speed\n"
		"# within +-%g %% of the nominal (uniform). Seed %lu.\n\n",
		SD_U, SD_PSI / DEG, SD_DELTA / DEG, SD_N, SD_R / DEG, SD_F[0], SD_F[1], SD_F[2], BIAS_F[0],
		BIAS_F[1], BIAS_F[2], SET_DRIFT / DEG, SET_RUDDER / DEG, 100 * SET_N, 100 * SPEED_SCATTER,
		SEED);
	fprintf(f, "[campaign]\n"
		   "name = simman-like\n"
		   "description = KVLCC2-like tanker model: steady captive tests at one propeller rate on a known model\n"
		   "runs = runs.csv\n"
		   "forces_include_inertia = yes\n\n");
	fprintf(f, "[ship]\n"
		   "name = KVLCC2-like tanker (model 1:%g)\n"
		   "lpp = %.6g m\n"
		   "beam = 1.2688 m\n"
		   "draught = 0.455 m\n"
		   "mass = %.8g kg\n"
		   "iz = %.8g kg*m^2\n"
		   "xg = %.8g m\n"
		   "rho = %.6g kg/m^3\n"
		   "scale = %g\n"
		   "cb = 0.8098\n\n",
		g->ship.scale, g->ship.lpp, g->ship.mass, g->ship.iz, g->ship.xg, g->ship.rho,
		g->ship.scale);
	fprintf(f, "[condition deep]\n"
		   "h_T = %g\n"
		   "speed = %g\n"
		   "propeller_rate = %g\n"
		   "pool = yes\n",
		H_T, g->U0, N0);
	close_out(f, "campaign.ini");
}

static void write_runs(const char *dir, const gen *g, const plan *p)
{
	char logdir[4096];
	snprintf(logdir, sizeof logdir, "%s/logs", dir);
	if (mkdir(logdir, 0777) != 0 && errno != EEXIST) {
		fprintf(stderr, "gen_simman: cannot create %s: %s\n", logdir, strerror(errno));
		exit(1);
	}
	FILE *f = open_out(dir, "runs.csv");
	fprintf(f, "# runs of the simman-like campaign (tests/gen_simman.c). Logged runs: nominal values, the log holds\n"
		   "# the measured ones. Table runs (empty file): measured means of the steady window, as SPEC-14.\n");
	fprintf(f, "id,file,mode,condition,h_T,speed [m/s],drift [deg],rudder [deg],radius [m],"
		   "yaw_rate [deg/s],propeller_rate [rps],eta,X [N],Y [N],N [N*m],sd_X [N],sd_Y [N],"
		   "sd_N [N*m],samples,repeat,note\n");
	for (size_t i = 0; i < p->n; i++) {
		const plan_run *r = &p->run[i];
		meas m;
		if (!r->table) {
			char name[64];
			snprintf(name, sizeof name, "logs/%s.csv", r->id);
			FILE *lf = open_out(dir, name);
			fprintf(lf, "# simman-like run %s: %s (tests/gen_simman.c)\n", r->id, r->note);
			fprintf(lf, "time [s],U [m/s],%s,delta [deg],n [rps],X [N],Y [N],N [N*m]\n",
				r->mode == 'H' ? "r [deg/s]" : "psi [deg]");
			run_simulate(g, r, run_seed(SEED, i), SIM_SAMPLES, lf, &m);
			close_out(lf, name);
			fprintf(f, "%s,logs/%s.csv,%c,deep,%g,%.4g,%g,%g,", r->id, r->id, r->mode, H_T,
				g->U0 * r->speed_ratio, r->drift, r->rudder);
			if (r->radius != 0)
				fprintf(f, "%g", r->radius);
			fprintf(f, ",,%g,,,,,,,,,", N0);
		} else {
			/* simulated as a log that nobody keeps: the table holds its means */
			run_simulate(g, r, run_seed(SEED, i), SIM_SAMPLES, NULL, &m);
			const double eta = (m.n / N0) * (g->U0 / m.U);
			fprintf(f, "%s,,%c,deep,%g,%.6f,%.5f,%.4f,,", r->id, r->mode, H_T, m.U,
				m.beta / DEG, m.delta / DEG);
			if (r->mode == 'H')
				fprintf(f, "%.5f", m.r / DEG);
			fprintf(f, ",,%.6f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%d,", eta, m.F[0], m.F[1], m.F[2],
				m.sd[0], m.sd[1], m.sd[2], m.samples);
		}
		fprintf(f, "%s,%s\n", r->repeat ? r->repeat : "", r->note);
	}
	close_out(f, "runs.csv");
}

/* ---- the Monte Carlo behind the tolerances ---- */
typedef struct fitdef {
	const char *name;
	int static_u0;          /* only the logged A and B runs at U0, eta = 1 nominal */
	size_t nterm[3];
	pmm_term term[3][32];
	double truth[3][32];
} fitdef;

/* The fit's terms: every term of the model without accelerations; for
 * static_u0 those with v' or delta only (no r), the eta factors dropped and
 * the coefficients summed at eta = 1. */
static void fitdef_build(fitdef *fd, const pmm_model *model, int static_u0)
{
	const pmm_condition *c = pmm_model_condition(model, 0);
	memset(fd, 0, sizeof *fd);
	fd->name = static_u0 ? "static-U0" : "full";
	fd->static_u0 = static_u0;
	for (int e = 0; e < 3; e++)
		for (size_t i = 0; i < c->ncoef[e]; i++) {
			pmm_term t = c->coef[e][i].term;
			if (t.e[PMM_F_UD] || t.e[PMM_F_VD] || t.e[PMM_F_RD])
				continue;
			if (static_u0) {
				if (t.e[PMM_F_R] || t.e[PMM_F_AR] ||
				    ((t.e[PMM_F_V] || t.e[PMM_F_AV]) && (t.e[PMM_F_D] || t.e[PMM_F_AD])))
					continue;
				t.e[PMM_F_N] = 0;
				t.e[PMM_F_AN] = 0;
			}
			size_t k = 0;
			while (k < fd->nterm[e] && memcmp(&fd->term[e][k], &t, sizeof t) != 0)
				k++;
			if (k == fd->nterm[e]) {
				fd->term[e][k] = t;
				fd->nterm[e]++;
			}
			fd->truth[e][k] += c->coef[e][i].value;
		}
}

static int in_fit(const fitdef *fd, const plan_run *r)
{
	return !fd->static_u0 || (!r->table && (r->mode == 'A' || r->mode == 'B') && r->speed_ratio == 1.0);
}

/* One row of equation e: the terms at the measured state, the prime force
 * with the rigid-body force added back. */
static double row(const gen *g, const fitdef *fd, int e, const meas *m, double *x)
{
	const double L = g->ship.lpp;
	pmm_state s;
	steady_state(g, m->U, m->beta, m->delta, fd->static_u0 ? 1.0 : (m->n / N0) * (g->U0 / m->U), m->r,
		     &s);
	for (size_t j = 0; j < fd->nterm[e]; j++)
		x[j] = pmm_term_value(&fd->term[e][j], &s);
	double rb[3];
	rigid_steady(g, m->U, m->beta, m->r, rb);
	return (m->F[e] + rb[e]) / (qdyn(g, m->U) * (e == 2 ? L : 1.0));
}

static void monte_carlo(const char *dir, const gen *g, const plan *p, const fitdef *fds, int nfd)
{
	FILE *f = open_out(dir, "tolerances.csv");
	fprintf(f, "fit,equation,term,true,mean,sd,tolerance,expected_t,required\n");
	static meas ms[PLAN_MAX];
	for (int k = 0; k < nfd; k++) {
		const fitdef *fd = &fds[k];
		double mean[3][32] = {{0}}, m2[3][32] = {{0}};
		for (int rep = 0; rep < MC_REPEATS; rep++) {
			for (size_t i = 0; i < p->n; i++)
				run_simulate(g, &p->run[i], run_seed(MC_SEED + (unsigned long)rep, i),
					     SIM_MEANS, NULL, &ms[i]);
			for (int e = 0; e < 3; e++) {
				const size_t np = fd->nterm[e];
				double *X = malloc(p->n * np * sizeof *X), *y = malloc(p->n * sizeof *y);
				if (!X || !y) {
					fprintf(stderr, "gen_simman: out of memory\n");
					exit(1);
				}
				size_t nr = 0;
				for (size_t i = 0; i < p->n; i++)
					if (in_fit(fd, &p->run[i])) {
						y[nr] = row(g, fd, e, &ms[i], &X[nr * np]);
						nr++;
					}
				pmm_regress_input in = {.n = nr, .p = np, .X = X, .y = y,
							.flags = PMM_REGRESS_NO_ROW_VECTORS};
				pmm_regress_result *res = NULL;
				pmm_error err = {0};
				int rc = pmm_regress_dense(&in, &res, &err);
				if (rc != PMM_OK) {
					fprintf(stderr, "gen_simman: Monte Carlo fit %s %c failed: %s\n",
						fd->name, "XYN"[e], rc == PMM_ESINGULAR ? "rank deficient" : err.text);
					exit(1);
				}
				for (size_t j = 0; j < np; j++) {
					/* Welford */
					double d = res->coef[j].value - mean[e][j];
					mean[e][j] += d / (rep + 1);
					m2[e][j] += d * (res->coef[j].value - mean[e][j]);
				}
				pmm_regress_result_free(res);
				free(X);
				free(y);
			}
		}
		for (int e = 0; e < 3; e++)
			for (size_t j = 0; j < fd->nterm[e]; j++) {
				char name[PMM_TERM_TEXT_MAX];
				pmm_term_format(&fd->term[e][j], PMM_EQ_NONE, PMM_TERM_CANON, name, sizeof name);
				const double sd = sqrt(m2[e][j] / (MC_REPEATS - 1));
				const double t = fabs(fd->truth[e][j]) / sd;
				fprintf(f, "%s,%c,%s,%.6g,%.6g,%.3g,%.3g,%.3g,%s\n", fd->name, "XYN"[e], name,
					fd->truth[e][j], mean[e][j], sd, TOL_SD * sd, t,
					t >= REQUIRED_T ? "yes" : "no");
			}
	}
	close_out(f, "tolerances.csv");
}

int main(int argc, char **argv)
{
	if (argc != 3) {
		fprintf(stderr, "usage: gen_simman MODEL OUTDIR\n"
				"writes the simman-like campaign (campaign.ini, runs.csv, logs/, tolerances.csv)\n");
		return 2;
	}
	pmm_model *model = NULL;
	pmm_error err = {0};
	if (pmm_model_read(argv[1], &model, &err) != PMM_OK) {
		fprintf(stderr, "%s:%ld: %s\n", err.file, err.line, err.text);
		return 2;
	}
	const pmm_condition *c = pmm_model_condition(model, 0);
	const pmm_quantity *lpp = pmm_model_ship(model, PMM_SHIP_LPP);
	const pmm_quantity *rho = pmm_model_ship(model, PMM_SHIP_RHO);
	const pmm_quantity *scale = pmm_model_ship(model, PMM_SHIP_SCALE);
	if (pmm_model_condition_count(model) != 1 || !c || isnan(c->speed.value) || isnan(lpp->value) ||
	    isnan(rho->value) || isnan(scale->value)) {
		fprintf(stderr, "gen_simman: %s: expected one condition with U0, and Lpp, rho and scale\n",
			argv[1]);
		pmm_model_free(model);
		return 2;
	}
	if (mkdir(argv[2], 0777) != 0 && errno != EEXIST) {
		fprintf(stderr, "gen_simman: cannot create %s: %s\n", argv[2], strerror(errno));
		pmm_model_free(model);
		return 1;
	}
	gen g;
	memset(&g, 0, sizeof g);
	pmm_model_compiled *mc = NULL;
	if (pmm_model_compile(model, 0, PMM_MODEL_NO_OVERLAY, &mc) != PMM_OK) {
		fprintf(stderr, "gen_simman: cannot compile %s\n", argv[1]);
		pmm_model_free(model);
		return 1;
	}
	g.model = mc;
	g.U0 = c->speed.value;
	const double L = lpp->value, half_rho = 0.5 * rho->value;
	g.ship.lpp = L;
	g.ship.rho = rho->value;
	g.ship.scale = scale->value;
	/* the particulars in SI from the prime ones: m = m' rho/2 L^3, ... */
	g.ship.mass = c->mass[PMM_MASS_M].value * half_rho * L * L * L;
	g.ship.iz = c->mass[PMM_MASS_IZ].value * half_rho * L * L * L * L * L;
	g.ship.xg = c->mass[PMM_MASS_XG].value * L;
	/* what the campaign file will say, so that the rigid-body forces
	 * written equal those the analysis removes */
	char buf[64];
	snprintf(buf, sizeof buf, "%.8g", g.ship.mass);
	g.ship.mass = strtod(buf, NULL);
	snprintf(buf, sizeof buf, "%.8g", g.ship.iz);
	g.ship.iz = strtod(buf, NULL);
	snprintf(buf, sizeof buf, "%.8g", g.ship.xg);
	g.ship.xg = strtod(buf, NULL);

	static plan p;
	plan_build(&p, L);
	write_campaign(argv[2], &g);
	write_runs(argv[2], &g, &p);
	fitdef fds[2];
	fitdef_build(&fds[0], model, 0);
	fitdef_build(&fds[1], model, 1);
	monte_carlo(argv[2], &g, &p, fds, 2);
	pmm_model_compiled_free(mc);
	pmm_model_free(model);
	return 0;
}
