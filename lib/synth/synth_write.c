/* The virtual campaign on disk: one CSV log per planned run, the runs list
 * with each run's nominal values, and the campaign file with the ship, the
 * channel map and the analysis settings, in the formats of
 * docs/campaign-format.md, so that pmm harmonics reads them unchanged (the
 * writer reads its campaign back to make sure).
 *
 * Reproducibility is the point: numbers are written in a fixed format (a
 * fixed number of significant digits, or the shortest text that reads back to
 * the same double), noise seeds come from the plan seed and the run id, and no
 * file holds a time stamp, a path or a version, so that a plan and a seed
 * always give the same bytes and a shipped campaign can be checked against a
 * freshly generated one.
 *
 * The campaign is built whole in a new folder beside the target
 * (.NAME.synth-PID.XXXXXX) and swapped in with one rename (an atomic
 * exchange when the target exists), so that a failed or interrupted synth
 * leaves the old campaign as it was, and two synths into one folder each
 * swap in a complete campaign of their own: the last one wins, never a
 * mixture. */
#define _GNU_SOURCE  /* renameat2 */
#include <pmm/synth.h>
#include <pmm/units.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define DEG (M_PI / 180.0)

/* The logged columns, in file order. */
static const int log_channels[] = {PMM_CH_TIME, PMM_CH_SPEED, PMM_CH_SWAY, PMM_CH_YAW,
				   PMM_CH_YAW_RATE, PMM_CH_RUDDER, PMM_CH_PROPELLER, PMM_CH_ETA, PMM_CH_X,
				   PMM_CH_Y, PMM_CH_N};
#define NLOG (sizeof log_channels / sizeof log_channels[0])

static const char *default_column(int id)
{
	switch (id) {
	case PMM_CH_TIME: return "time";
	case PMM_CH_SPEED: return "U";
	case PMM_CH_SWAY: return "y";
	case PMM_CH_YAW: return "psi";
	case PMM_CH_YAW_RATE: return "r";
	case PMM_CH_RUDDER: return "delta";
	case PMM_CH_PROPELLER: return "n";
	case PMM_CH_ETA: return "eta";
	case PMM_CH_X: return "X";
	case PMM_CH_Y: return "Y";
	default: return "N";
	}
}

/* ---- numbers ---- */

/* The shortest %.Ng (15 <= N <= 17) that reads back to x; no negative zero. */
static int fmt_exact(char *buf, size_t size, double x)
{
	if (x == 0)
		return snprintf(buf, size, "0");
	int k = 0;
	for (int p = 15; p <= 17; p++) {
		k = snprintf(buf, size, "%.*g", p, x);
		if (strtod(buf, NULL) == x)
			break;
	}
	return k;
}

static int fmt_num(char *buf, size_t size, double x, int digits)
{
	if (digits <= 0)
		return fmt_exact(buf, size, x);
	if (x == 0)
		return snprintf(buf, size, "0");
	int k = snprintf(buf, size, "%.*g", digits, x);
	if (k == 2 && buf[0] == '-' && buf[1] == '0')
		return snprintf(buf, size, "0");
	return k;
}

static const char *exact(char *buf, size_t size, double x)
{
	fmt_exact(buf, size, x);
	return buf;
}

/* A value for people (nominal values, comments): 12 digits, tiny as 0. */
static const char *nominal(char *buf, size_t size, double x)
{
	snprintf(buf, size, "%.12g", fabs(x) < 1e-13 ? 0.0 : x);
	return buf;
}

/* ---- files ---- */

/* Files are written straight into the temporary folder: only the folder's
 * swap gives them their finished names. */
static FILE *open_out(const char *path)
{
	return fopen(path, "w");
}

static int close_file(FILE *f, const char *path, pmm_error *err)
{
	errno = 0;
	int bad = ferror(f);
	int e = errno;
	if (fclose(f) != 0 || bad) {
		e = errno ? errno : e;
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "write failed (%s)",
				     e ? strerror(e) : "I/O error");
	}
	return PMM_OK;
}

/* Whether a run of mode logs channel id (mode 0: any run of the plan but a
 * rotating arm's): the propeller when the plan has n0, the yaw rate in a
 * rotating-arm run (its heading to the arm is the drift, its turn the arm's). */
static int turns(int mode)
{
	const pmm_mode_desc *d = pmm_mode_find(mode);
	return d && d->varied == PMM_VARIED_YAW_RATE;
}

static int logged(const pmm_synth_plan *p, int mode, int id)
{
	if (id == PMM_CH_YAW_RATE)
		return turns(mode);
	return id != PMM_CH_PROPELLER || p->prop_rate > 0;
}

static const char *column(const pmm_synth_plan *p, int id)
{
	return p->channel[id].mapped ? p->channel[id].column : default_column(id);
}

/* ---- one run log ---- */

struct writer {
	const pmm_synth_plan *p;
	const char *dir;
	const char *label;
	pmm_synth_setup setup;
	pmm_synth_summary sum;
	pmm_error *err;
	int (*stop)(void *);   /* asked between runs; nonzero stops */
	void *stop_user;
};

static int stopped(const struct writer *w)
{
	return w->stop && w->stop(w->stop_user);
}

static size_t write_rows(FILE *f, const pmm_synth_plan *p, int mode, double *const ch[PMM_CH_COUNT],
			 size_t n)
{
	char line[64 * NLOG];
	size_t bytes = 0;
	for (size_t i = 0; i < n; i++) {
		size_t k = 0;
		for (size_t j = 0; j < NLOG; j++) {
			int id = log_channels[j];
			if (!logged(p, mode, id))
				continue;
			if (k)
				line[k++] = ',';
			double raw = ch[id][i] / p->channel[id].factor;
			k += (size_t)(id == PMM_CH_TIME ? fmt_exact(line + k, 40, raw)
							: fmt_num(line + k, 40, raw, p->digits));
		}
		line[k++] = '\n';
		fwrite(line, 1, k, f);
		bytes += k;
	}
	return bytes;
}

static int write_log(struct writer *w, const pmm_synth_planned *r)
{
	const pmm_synth_plan *p = w->p;
	char path[2 * PMM_PATH_MAX];
	snprintf(path, sizeof path, "%s/runs/%s.csv", w->dir, r->id);
	double *buf = malloc(r->nsamples * PMM_CH_COUNT * sizeof *buf);
	if (!buf)
		return pmm_error_set(w->err, PMM_ENOMEM, path, 0, 0, "out of memory");
	double *ch[PMM_CH_COUNT];
	for (int c = 0; c < PMM_CH_COUNT; c++)
		ch[c] = buf + (size_t)c * r->nsamples;
	int st = pmm_synth_run(&w->setup, &r->motion, p->rate, r->nsamples,
			       pmm_synth_run_seed(p->seed, r->id), ch);
	if (st != PMM_OK) {
		free(buf);
		return pmm_error_set(w->err, st, path, 0, 0, "cannot synthesise run %s", r->id);
	}
	FILE *f = open_out(path);
	if (!f) {
		free(buf);
		return pmm_error_set(w->err, PMM_EIO, path, 0, 0, "cannot write (%s)", strerror(errno));
	}
	char head[1024];
	size_t k = (size_t)snprintf(head, sizeof head, "# pmm synth: run %s, mode %c (%s), model %s\n",
				    r->id, r->motion.mode, pmm_mode_name(r->motion.mode), w->label);
	for (size_t j = 0; j < NLOG; j++)
		if (logged(p, r->motion.mode, log_channels[j]))
			k += (size_t)snprintf(head + k, sizeof head - k, "%s%s", j ? "," : "",
					      column(p, log_channels[j]));
	k += (size_t)snprintf(head + k, sizeof head - k, "\n");
	fputs(head, f);
	w->sum.nbytes += k + write_rows(f, p, r->motion.mode, ch, r->nsamples);
	w->sum.nsamples += r->nsamples;
	free(buf);
	return close_file(f, path, w->err);
}

/* ---- the runs list ---- */

/* A note for people: the grid point in the plan's terms. */
static void run_note(const pmm_synth_planned *r, double L, char *buf, size_t size)
{
	const pmm_synth_motion *m = &r->motion;
	const double U = m->speed, w = m->omega;
	const pmm_mode_desc *d = pmm_mode_find(m->mode);
	const unsigned mo = d ? d->motion : 0u;
	if (d && d->varied == PMM_VARIED_DRIFT)
		snprintf(buf, size, "static drift %.4g deg; eta %.4g", m->drift / DEG, m->eta);
	else if (d && d->varied == PMM_VARIED_DRIFT_RUDDER)
		snprintf(buf, size, "static drift %.4g deg and rudder %.4g deg; eta %.4g", m->drift / DEG,
			 m->rudder / DEG, m->eta);
	else if (d && d->varied == PMM_VARIED_YAW_RATE)
		snprintf(buf, size, "rotating arm r' %.4g (radius %.4g m); drift %.4g deg; rudder %.4g deg; eta %.4g",
			 m->yaw_rate * L / U, U / m->yaw_rate, m->drift / DEG, m->rudder / DEG, m->eta);
	else if (d && d->varied == PMM_VARIED_RUDDER)
		snprintf(buf, size, "static rudder %.4g deg; eta %.4g", m->rudder / DEG, m->eta);
	else if (mo == PMM_MOTION_SWAY)
		snprintf(buf, size, "pure sway v'a %.4g; omega' %.4g", m->sway_amplitude * w / U, w * L / U);
	else if (mo == PMM_MOTION_YAW)
		snprintf(buf, size, "yaw r'a %.4g (peak heading %.4g deg; strut %.4g m); drift %.4g deg; omega' %.4g",
			 atan(m->sway_amplitude * w / U) * w * L / U, atan(m->sway_amplitude * w / U) / DEG,
			 m->sway_amplitude, m->drift / DEG, w * L / U);
	else if (mo == (PMM_MOTION_SWAY | PMM_MOTION_YAW))
		snprintf(buf, size, "combined v'a %.4g r'a %.4g; sway %.4g deg ahead of yaw; drift %.4g deg",
			 m->sway_amplitude * w / U, m->yaw_amplitude * w * L / U, m->phase / DEG, m->drift / DEG);
	else
		snprintf(buf, size, "surge u'a %.4g; omega' %.4g", m->surge_amplitude * w / U, w * L / U);
}

static void run_row(FILE *f, const pmm_synth_planned *r, double L, int arm)
{
	const pmm_synth_motion *m = &r->motion;
	char b[12][40], note[256];
	int dyn = pmm_mode_is_dynamic(m->mode);
	const unsigned mo = pmm_mode_motion(m->mode);
	/* the peak heading: of the tangent path in yaw, the yaw drive's in combined */
	double yaw = mo == PMM_MOTION_YAW ? atan(m->sway_amplitude * m->omega / m->speed)
		     : mo == (PMM_MOTION_SWAY | PMM_MOTION_YAW) ? m->yaw_amplitude : 0;
	run_note(r, L, note, sizeof note);
	fprintf(f, "%s,runs/%s.csv,%c,%s,%s,%s,%s,%s,%s,%s,%s,%s,", r->id, r->id, m->mode,
		nominal(b[0], 40, r->h_T), nominal(b[1], 40, m->speed), nominal(b[2], 40, m->drift / DEG),
		nominal(b[3], 40, m->rudder / DEG), nominal(b[4], 40, m->eta),
		dyn ? nominal(b[5], 40, m->sway_amplitude) : "", dyn ? nominal(b[6], 40, yaw / DEG) : "",
		dyn ? nominal(b[7], 40, m->surge_amplitude) : "", dyn ? nominal(b[8], 40, m->omega) : "");
	if (arm)  /* the yaw rate column, in a plan with rotating-arm runs */
		fprintf(f, "%s,", turns(m->mode) ? nominal(b[9], 40, m->yaw_rate / DEG) : "");
	fprintf(f, "%s\n", note);
}

static int write_runs(struct writer *w, const pmm_synth_planned *run, size_t n)
{
	char path[2 * PMM_PATH_MAX];
	snprintf(path, sizeof path, "%s/runs.csv", w->dir);
	FILE *f = open_out(path);
	if (!f)
		return pmm_error_set(w->err, PMM_EIO, path, 0, 0, "cannot write (%s)", strerror(errno));
	fprintf(f, "# runs of '%s' (pmm synth): nominal values; the logs hold the motion itself\n",
		w->p->name);
	int arm = 0;
	for (size_t i = 0; i < n; i++)
		arm |= turns(run[i].motion.mode);
	fprintf(f, "id,file,mode,h_T,speed [m/s],drift [deg],rudder [deg],eta,sway_amplitude [m],"
		   "yaw_amplitude [deg],surge_amplitude [m],frequency [rad/s],%snote\n",
		arm ? "yaw_rate [deg/s]," : "");
	for (size_t i = 0; i < n; i++)
		run_row(f, &run[i], w->p->ship.lpp, arm);
	return close_file(f, path, w->err);
}

/* ---- the campaign file ---- */

static void header_comments(FILE *f, const struct writer *w)
{
	const pmm_synth_plan *p = w->p;
	const pmm_ship *s = &w->setup.ship;
	const char *plan = strrchr(p->path, '/') ? strrchr(p->path, '/') + 1 : p->path;
	double hq = 0.5 * s->rho * s->lpp * s->lpp * s->lpp;
	char b[4][40];
	fprintf(f, "# A simulated PMM campaign written by pmm synth (docs/synth.md). Regenerate, do not edit:\n"
		   "# every number here and in runs/ follows from the model %s, the plan %s, seed %llu.\n",
		w->label, plan[0] ? plan : "(built in code)", (unsigned long long)p->seed);
	fprintf(f, "# Forces: the model's X', Y', N' (added-mass terms included) at the exact ship-axis state,\n"
		   "# prime system with U = the run's nominal carriage speed and u = (u_ship - U0)/U0,\n"
		   "# times 1/2 rho U^2 Lpp^2 (Lpp^3 for N)%s.\n",
		p->include_inertia ? ", less the rigid-body forces (dynamometer inside the model)" : "");
	fprintf(f, "# Inertia: mass %s kg, so m' = mass/(rho/2 Lpp^3) = %s; Iz = %s kg m^2 (I'z = %s).\n"
		   "# The model file's m' and I'z (below) are not used by synth: its forces hold no m' terms.\n",
		exact(b[0], 40, s->mass), nominal(b[1], 40, s->mass / hq), nominal(b[2], 40, s->iz),
		nominal(b[3], 40, s->iz / (hq * s->lpp * s->lpp)));
}

static void condition_comment(FILE *f, const pmm_model *m, size_t ci)
{
	const pmm_condition *c = pmm_model_condition(m, ci);
	char b[3][40];
	fprintf(f, "# Condition h/T %g Fn %g%s: U0 %s m/s; model file m' %s, I'z %s\n", c->h_T, c->Fn,
		c->regime == PMM_REGIME_ASTERN ? " astern (propeller reversed; over the ahead condition)" : "",
		nominal(b[0], 40, c->speed.value), nominal(b[1], 40, c->mass[PMM_MASS_M].value),
		nominal(b[2], 40, c->mass[PMM_MASS_IZ].value));
}

static void noise_comment(FILE *f, const pmm_synth_plan *p)
{
	static const int ids[] = {PMM_CH_SPEED, PMM_CH_SWAY, PMM_CH_YAW, PMM_CH_YAW_RATE, PMM_CH_RUDDER,
				  PMM_CH_PROPELLER, PMM_CH_ETA, PMM_CH_X, PMM_CH_Y, PMM_CH_N};
	char b[40];
	for (int pass = 0; pass < 2; pass++) {
		const double *x = pass ? p->offset : p->noise;
		fprintf(f, "# %s (SI: m/s, m, rad, rps, N, N m):", pass ? "Zero offsets" : "Noise sd per sample");
		int any = 0;
		for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++)
			if (x[ids[i]] != 0) {
				fprintf(f, " %s %s", pmm_campaign_channel_key(ids[i]), nominal(b, sizeof b, x[ids[i]]));
				any = 1;
			}
		fprintf(f, "%s\n", any ? "" : " none");
	}
	fprintf(f, "# Numbers: %s significant digits (time exact).\n",
		p->digits ? nominal(b, sizeof b, p->digits) : "exact, up to 17");
}

static void ship_section(FILE *f, const struct writer *w)
{
	const pmm_synth_plan *p = w->p;
	const pmm_ship *s = &w->setup.ship;
	char b[40];
	fprintf(f, "\n[ship]\nname = %s\n", s->name[0] ? s->name : "model");
	fprintf(f, "lpp = %s m\n", exact(b, 40, s->lpp));
	fprintf(f, "beam = %s m\n", exact(b, 40, s->beam));
	fprintf(f, "draught = %s m\n", exact(b, 40, s->draught));
	fprintf(f, "mass = %s kg\n", exact(b, 40, s->mass));
	if (p->ship.iz > 0)
		fprintf(f, "iz = %s kg*m^2\n", exact(b, 40, s->iz));
	else
		fprintf(f, "radius_of_gyration = %s m\n", exact(b, 40, s->kzz));
	fprintf(f, "xg = %s m\n", exact(b, 40, s->xg));
	fprintf(f, "rho = %s kg/m^3\n", exact(b, 40, s->rho));
	fprintf(f, "scale = %s\n", exact(b, 40, s->scale));
	if (!isnan(p->cb))
		fprintf(f, "cb = %s\n", exact(b, 40, p->cb));
	if (p->ship_note[0])
		fprintf(f, "note = %s\n", p->ship_note);
}

static void channels_section(FILE *f, const pmm_synth_plan *p)
{
	int any = 0;
	for (size_t j = 0; j < NLOG; j++) {
		const pmm_channel *c = &p->channel[log_channels[j]];
		if (!c->mapped || !logged(p, 0, log_channels[j]))
			continue;
		if (!any++)
			fprintf(f, "\n[channels]\n");
		double uf = 1.0;
		pmm_units_factor(pmm_synth_channel_dimension(log_channels[j]), c->unit, &uf);
		fprintf(f, "%s = %s %s", pmm_campaign_channel_key(log_channels[j]), c->column, c->unit);
		if (c->factor != uf) {
			char b[40];
			fprintf(f, " %s", exact(b, 40, c->factor / uf));
		}
		fprintf(f, "\n");
	}
}

static int write_campaign(struct writer *w, const pmm_model *m, const pmm_synth_planned *run,
			  size_t n)
{
	const pmm_synth_plan *p = w->p;
	char path[2 * PMM_PATH_MAX], b[40];
	snprintf(path, sizeof path, "%s/campaign.ini", w->dir);
	FILE *f = open_out(path);
	if (!f)
		return pmm_error_set(w->err, PMM_EIO, path, 0, 0, "cannot write (%s)", strerror(errno));
	header_comments(f, w);
	for (size_t i = 0; i < n; i++) {
		if (i == 0 || run[i].condition != run[i - 1].condition)
			condition_comment(f, m, run[i].condition);
		if (run[i].overlay != PMM_MODEL_NO_OVERLAY &&
		    (i == 0 || run[i].overlay != run[i - 1].overlay))
			condition_comment(f, m, run[i].overlay);
	}
	noise_comment(f, p);
	fprintf(f, "\n[campaign]\nname = %s\n", p->name);
	if (p->description[0])
		fprintf(f, "description = %s\n", p->description);
	fprintf(f, "runs = runs.csv\nforces_include_inertia = %s\n", p->include_inertia ? "yes" : "no");
	ship_section(f, w);
	channels_section(f, p);
	fprintf(f, "\n[analysis]\n");
	if (!p->has_skip_periods)
		fprintf(f, "skip_periods = %s\n", exact(b, 40, p->transient_periods));
	fputs(p->analysis, f);
	return close_file(f, path, w->err);
}

/* ---- the whole campaign ---- */

/* The ship the campaign states: Iz from the radius of gyration, 0.25 Lpp
 * assumed when the plan gives neither (as the campaign reader does). */
static pmm_ship campaign_ship(const pmm_synth_plan *p)
{
	pmm_ship s = p->ship;
	if (!(s.iz > 0) && !(s.kzz > 0)) {
		s.kzz = 0.25 * s.lpp;
		s.iz_assumed = 1;
	}
	s.iz = s.iz > 0 ? s.iz : 0;
	pmm_synth_ship_complete(&s);
	s.xg_assumed = 0;
	return s;
}

static int write_logs(struct writer *w, const pmm_model *m, const pmm_synth_planned *run, size_t n)
{
	pmm_model_compiled *c = NULL;
	int st = PMM_OK;
	for (size_t i = 0; st == PMM_OK && i < n; i++) {
		if (i == 0 || run[i].condition != run[i - 1].condition || run[i].overlay != run[i - 1].overlay) {
			pmm_model_compiled_free(c);
			c = NULL;
			st = pmm_model_compile(m, run[i].condition, run[i].overlay, &c);
			if (st != PMM_OK) {
				/* out of memory is not the model's fault */
				int why = st;
				st = why == PMM_ENOMEM ? PMM_ENOMEM : PMM_EDATA;
				pmm_error_set(w->err, st, NULL, 0, 0,
					      "cannot compile the model's condition h/T %g Fn %g (%s)",
					      run[i].h_T, run[i].Fn, pmm_error_string(why));
				break;
			}
			/* astern: the overlay's U0, the speed its coefficients refer to */
			const pmm_condition *cd = pmm_model_condition(
				m, run[i].overlay != PMM_MODEL_NO_OVERLAY ? run[i].overlay : run[i].condition);
			w->setup.model = c;
			w->setup.U0 = isfinite(cd->speed.value) ? cd->speed.value : w->p->speed;
			w->sum.nconditions++;
		}
		st = stopped(w) ? pmm_error_set(w->err, PMM_EIO, NULL, 0, 0,
						"interrupted: the old campaign is unchanged")
				: write_log(w, &run[i]);
	}
	pmm_model_compiled_free(c);
	return st;
}

static int read_back(struct writer *w, size_t nrun)
{
	char path[2 * PMM_PATH_MAX];
	snprintf(path, sizeof path, "%s/campaign.ini", w->dir);
	pmm_campaign *c = NULL;
	int st = pmm_campaign_read(path, &c, w->err);
	if (st == PMM_OK && c->nrun != nrun)
		st = pmm_error_set(w->err, PMM_EDATA, path, 0, 0,
				   "reads back with %zu runs instead of %zu", c->nrun, nrun);
	pmm_campaign_free(c);
	return st;
}

/* ---- the folder swap ---- */

/* Removes path and, when it is a folder, everything in it. */
static void remove_tree(const char *path)
{
	struct stat sb;
	if (lstat(path, &sb) != 0)
		return;
	if (S_ISDIR(sb.st_mode)) {
		DIR *d = opendir(path);
		if (d) {
			struct dirent *e;
			char sub[PATH_MAX];
			while ((e = readdir(d)))
				if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
				    snprintf(sub, sizeof sub, "%s/%s", path, e->d_name) < (int)sizeof sub)
					remove_tree(sub);
			closedir(d);
		}
		rmdir(path);
	} else {
		unlink(path);
	}
}

/* Where the campaign goes: the target folder split into its parent and
 * name (a symbolic link to a folder is followed). */
struct target {
	char path[PATH_MAX];    /* the folder */
	char parent[PATH_MAX];
	char name[NAME_MAX + 1];
	int exists;
	char tmp[PATH_MAX];     /* the folder being built */
};

static int target_of(const char *dir, struct target *t, pmm_error *err)
{
	struct stat sb;
	memset(t, 0, sizeof *t);
	if (stat(dir, &sb) == 0) {
		if (!S_ISDIR(sb.st_mode))
			return pmm_error_set(err, PMM_EIO, dir, 0, 0,
					     "cannot create the folder (a file of that name exists)");
		if (!realpath(dir, t->path))
			return pmm_error_set(err, PMM_EIO, dir, 0, 0, "cannot resolve the folder (%s)",
					     strerror(errno));
		t->exists = 1;
	} else if (snprintf(t->path, sizeof t->path, "%s", dir) >= (int)sizeof t->path) {
		return pmm_error_set(err, PMM_EIO, dir, 0, 0, "the folder's path is too long");
	}
	size_t n = strlen(t->path);
	while (n > 1 && t->path[n - 1] == '/')
		t->path[--n] = '\0';
	const char *slash = strrchr(t->path, '/');
	const char *name = slash ? slash + 1 : t->path;
	if (!*name || !strcmp(name, ".") || !strcmp(name, ".."))
		return pmm_error_set(err, PMM_EIO, dir, 0, 0, "give the campaign folder by its name");
	if (snprintf(t->name, sizeof t->name, "%s", name) >= (int)sizeof t->name)
		return pmm_error_set(err, PMM_EIO, dir, 0, 0, "the folder's name is too long");
	if (!slash)
		snprintf(t->parent, sizeof t->parent, ".");
	else if (slash == t->path)
		snprintf(t->parent, sizeof t->parent, "/");
	else
		snprintf(t->parent, sizeof t->parent, "%.*s", (int)(slash - t->path), t->path);
	return PMM_OK;
}

/* The entries of an existing campaign folder that synth writes itself. */
static int synth_entry(const char *name)
{
	return !strcmp(name, "campaign.ini") || !strcmp(name, "runs.csv") || !strcmp(name, "runs");
}

static int ends_with(const char *s, const char *tail)
{
	size_t a = strlen(s), b = strlen(tail);
	return a >= b && !strcmp(s + a - b, tail);
}

/* An existing target may hold what synth writes (its old logs are dropped)
 * and files of the user's (a README), which are carried over; anything else
 * (a folder of the user's, or in runs/ anything but logs) is refused before
 * any work, since the swap would take it away. */
static int check_target(const struct target *t, pmm_error *err)
{
	if (!t->exists)
		return PMM_OK;
	char sub[PATH_MAX];
	DIR *d = opendir(t->path);
	if (!d)
		return pmm_error_set(err, PMM_EIO, t->path, 0, 0, "cannot read the folder (%s)", strerror(errno));
	struct dirent *e;
	int st = PMM_OK;
	while (st == PMM_OK && (e = readdir(d))) {
		if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
			continue;
		struct stat sb;
		if (snprintf(sub, sizeof sub, "%s/%s", t->path, e->d_name) >= (int)sizeof sub ||
		    lstat(sub, &sb) != 0)
			continue;
		if (!strcmp(e->d_name, "runs") && S_ISDIR(sb.st_mode)) {
			DIR *r = opendir(sub);
			struct dirent *f;
			while (r && st == PMM_OK && (f = readdir(r)))
				if (strcmp(f->d_name, ".") && strcmp(f->d_name, "..") &&
				    !ends_with(f->d_name, ".csv") && !ends_with(f->d_name, ".csv.tmp"))
					st = pmm_error_set(err, PMM_EDATA, sub, 0, 0,
							   "holds '%s', which is not a run log: pmm synth replaces "
							   "this folder whole; move it away or choose another folder",
							   f->d_name);
			if (r)
				closedir(r);
		} else if (!S_ISREG(sb.st_mode)) {
			st = pmm_error_set(err, PMM_EDATA, sub, 0, 0,
					   "is not a file: pmm synth replaces the campaign folder whole (files "
					   "of its own are kept); move it away or choose another folder");
		}
	}
	closedir(d);
	return st;
}

/* Copies the open file in to the open file out; 0, or -1 with errno. */
static int copy_fd(int in, int out)
{
	char buf[8192];
	for (;;) {
		ssize_t n = read(in, buf, sizeof buf);
		if (n == 0)
			return 0;
		if (n < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		for (ssize_t w = 0; w < n;) {
			ssize_t k = write(out, buf + w, (size_t)(n - w));
			if (k < 0 && errno != EINTR)
				return -1;
			if (k > 0)
				w += k;
		}
	}
}

/* Carries one of the user's files, NAME in the folder FROM, into the folder
 * TO (both open descriptors, so a concurrent rename of either does not
 * matter): a hard link, a copy where the file system has none. A file TO
 * already holds is left as it is. */
static int carry_file(int from, int to, const char *name, const char *shown, pmm_error *err)
{
	struct stat sb;
	if (fstatat(from, name, &sb, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(sb.st_mode))
		return PMM_OK;
	if (linkat(from, name, to, name, 0) == 0 || errno == EEXIST)
		return PMM_OK;
	/* gone since it was listed: another synth swapped FROM out and removed
	 * it; what it held is in that synth's campaign, which this one reads
	 * again when it swaps it out */
	if (errno == ENOENT)
		return PMM_OK;
	int fi = openat(from, name, O_RDONLY | O_CLOEXEC);
	if (fi < 0 && errno == ENOENT)
		return PMM_OK;
	int fo = fi < 0 ? -1 : openat(to, name, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
	if (fi >= 0 && fo < 0 && errno == EEXIST) {
		close(fi);
		return PMM_OK;
	}
	int bad = fi < 0 || fo < 0 || copy_fd(fi, fo) != 0;
	int e = errno;
	if (fo >= 0 && close(fo) != 0 && !bad) {
		bad = 1;
		e = errno;
	}
	if (fi >= 0)
		close(fi);
	if (bad)
		return pmm_error_set(err, PMM_EIO, shown, 0, 0, "cannot carry the file over into the new "
				     "campaign (%s)", strerror(e));
	return PMM_OK;
}

/* Carries the user's files of the folder FROM (a path) over into the folder
 * open as TO; what synth writes itself is not carried. */
static int carry_over(const char *from, int to, pmm_error *err)
{
	DIR *d = opendir(from);
	if (!d)
		return PMM_OK;  /* replaced meanwhile: nothing to carry */
	struct dirent *e;
	int st = PMM_OK;
	char shown[PATH_MAX];
	while (st == PMM_OK && (e = readdir(d))) {
		if (synth_entry(e->d_name) || !strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
			continue;
		snprintf(shown, sizeof shown, "%s/%s", from, e->d_name);
		st = carry_file(dirfd(d), to, e->d_name, shown, err);
	}
	closedir(d);
	return st;
}

/* Removes temporary folders of earlier synths into this target whose
 * process is gone (killed with SIGKILL or by a power cut). */
static void remove_stale(const struct target *t)
{
	char prefix[NAME_MAX + 16], sub[PATH_MAX];
	snprintf(prefix, sizeof prefix, ".%s.synth-", t->name);
	DIR *d = opendir(t->parent);
	if (!d)
		return;
	struct dirent *e;
	size_t np = strlen(prefix);
	while ((e = readdir(d))) {
		if (strncmp(e->d_name, prefix, np))
			continue;
		char *end;
		long pid = strtol(e->d_name + np, &end, 10);
		if (pid <= 0 || *end != '.' || pid == (long)getpid())
			continue;
		if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
			continue;  /* still running (or not ours to judge) */
		if (snprintf(sub, sizeof sub, "%s/%s", t->parent, e->d_name) < (int)sizeof sub)
			remove_tree(sub);
	}
	closedir(d);
}

/* Puts the finished folder t->tmp (open as NEW) in place of t->path. With
 * the target present, the two are exchanged atomically (the old campaign
 * then goes); a file system without the exchange gets two renames (for a
 * moment there is no campaign, never a mixed one). The user's files were
 * carried over before the swap; the folder actually swapped out is read
 * again before it goes, since another synth into the same folder may have
 * put it there meanwhile, and what it holds of the user's and the new folder
 * lacks is carried too: the last synth wins, with the user's files. */
static int swap_in(struct target *t, int new, pmm_error *err)
{
	if (rename(t->tmp, t->path) == 0)
		return PMM_OK;
	int e = errno;
	char old[PATH_MAX + 8];
	if (e != EEXIST && e != ENOTEMPTY)
		goto refused;
	if (renameat2(AT_FDCWD, t->tmp, AT_FDCWD, t->path, RENAME_EXCHANGE) == 0) {
		snprintf(old, sizeof old, "%s", t->tmp);  /* now the old campaign */
	} else {
		e = errno;
		if (e != EINVAL && e != ENOSYS)
			goto refused;
		snprintf(old, sizeof old, "%s.old", t->tmp);
		if (rename(t->path, old) != 0 || rename(t->tmp, t->path) != 0) {
			e = errno;
			rename(old, t->path);
			goto refused;
		}
	}
	if (carry_over(old, new, err) != PMM_OK)
		return pmm_error_set(err, PMM_EIO, old, 0, 0, "cannot carry the user's files over from the "
				     "previous campaign, which is kept here; the new campaign is in place "
				     "in %s without them", t->path);
	remove_tree(old);
	return PMM_OK;
refused:
	remove_tree(t->tmp);
	return pmm_error_set(err, PMM_EIO, t->path, 0, 0, "cannot put the new campaign in place (%s)",
			     strerror(e));
}

int pmm_synth_write_until(const pmm_model *model, const char *model_label,
			  const pmm_synth_plan *p, const char *dir, int (*stop)(void *),
			  void *stop_user, pmm_synth_summary *sum, pmm_error *err)
{
	if (!model || !p || !dir || !*dir)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	pmm_synth_planned *run = NULL;
	size_t n = 0;
	int st = pmm_synth_expand(model, p, &run, &n, err);
	if (st != PMM_OK)
		return st;
	struct target t;
	st = target_of(dir, &t, err);
	if (st == PMM_OK)
		st = check_target(&t, err);
	if (st != PMM_OK) {
		free(run);
		return st;
	}
	remove_stale(&t);
	if (snprintf(t.tmp, sizeof t.tmp, "%s/.%s.synth-%ld.XXXXXX", t.parent, t.name,
		     (long)getpid()) >= (int)sizeof t.tmp || !mkdtemp(t.tmp)) {
		int e = errno;
		free(run);
		return pmm_error_set(err, PMM_EIO, t.path, 0, 0, "cannot create the folder (%s)", strerror(e));
	}
	struct writer w = {.p = p, .dir = t.tmp, .label = model_label ? model_label : "model", .err = err,
			   .stop = stop, .stop_user = stop_user};
	w.setup.ship = campaign_ship(p);
	w.setup.include_inertia = p->include_inertia;
	w.setup.prop_rate = p->prop_rate;
	memcpy(w.setup.noise, p->noise, sizeof w.setup.noise);
	memcpy(w.setup.offset, p->offset, sizeof w.setup.offset);
	char runs_dir[PATH_MAX + 8];
	snprintf(runs_dir, sizeof runs_dir, "%s/runs", t.tmp);
	if (mkdir(runs_dir, 0777) != 0)
		st = pmm_error_set(err, PMM_EIO, t.path, 0, 0, "cannot create the folder (%s)", strerror(errno));
	if (st == PMM_OK)
		st = write_logs(&w, model, run, n);
	if (st == PMM_OK)
		st = write_runs(&w, run, n);
	if (st == PMM_OK)
		st = write_campaign(&w, model, run, n);
	if (st == PMM_OK)
		st = read_back(&w, n);
	int new = st == PMM_OK ? open(t.tmp, O_RDONLY | O_DIRECTORY | O_CLOEXEC) : -1;
	if (st == PMM_OK && new < 0)
		st = pmm_error_set(err, PMM_EIO, t.path, 0, 0, "cannot open the new folder (%s)",
				   strerror(errno));
	if (st == PMM_OK && t.exists)
		st = carry_over(t.path, new, err);
	if (st == PMM_OK && stopped(&w))
		st = pmm_error_set(err, PMM_EIO, t.path, 0, 0, "interrupted: the old campaign is unchanged");
	/* mkdtemp made the folder 0700; a campaign is as readable as any folder */
	mode_t mask = umask(0);
	umask(mask);
	if (st == PMM_OK && chmod(t.tmp, 0777 & ~mask) != 0)
		st = pmm_error_set(err, PMM_EIO, t.path, 0, 0, "cannot set the folder's mode (%s)",
				   strerror(errno));
	if (st == PMM_OK)
		st = swap_in(&t, new, err);
	else
		remove_tree(t.tmp);
	if (new >= 0)
		close(new);
	w.sum.nruns = n;
	if (sum)
		*sum = w.sum;
	free(run);
	return st;
}

int pmm_synth_write(const pmm_model *model, const char *model_label, const pmm_synth_plan *p,
		    const char *dir, pmm_synth_summary *sum, pmm_error *err)
{
	return pmm_synth_write_until(model, model_label, p, dir, NULL, NULL, sum, err);
}
