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
 * freshly generated one. */
#include <pmm/synth.h>
#include <pmm/units.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define DEG (M_PI / 180.0)

/* The logged columns, in file order. */
static const int log_channels[] = {PMM_CH_TIME, PMM_CH_SPEED, PMM_CH_SWAY, PMM_CH_YAW,
				   PMM_CH_RUDDER, PMM_CH_PROPELLER, PMM_CH_ETA, PMM_CH_X,
				   PMM_CH_Y, PMM_CH_N};
#define NLOG (sizeof log_channels / sizeof log_channels[0])

static const char *default_column(int id)
{
	switch (id) {
	case PMM_CH_TIME: return "time";
	case PMM_CH_SPEED: return "U";
	case PMM_CH_SWAY: return "y";
	case PMM_CH_YAW: return "psi";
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

static int make_dir(const char *path, pmm_error *err)
{
	struct stat sb;
	if (mkdir(path, 0777) == 0)
		return PMM_OK;
	if (errno == EEXIST && stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
		return PMM_OK;
	return pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot create the folder (%s)", strerror(errno));
}

/* Every file is written as PATH.tmp and renamed to PATH when complete, so
 * that a failed write (disk full, a size limit) never leaves a half-written
 * file under a name that looks finished. */
static FILE *open_tmp(const char *path)
{
	char tmp[2 * PMM_PATH_MAX + 8];
	snprintf(tmp, sizeof tmp, "%s.tmp", path);
	return fopen(tmp, "w");
}

static int close_file(FILE *f, const char *path, pmm_error *err)
{
	char tmp[2 * PMM_PATH_MAX + 8];
	snprintf(tmp, sizeof tmp, "%s.tmp", path);
	int bad = ferror(f);
	if (fclose(f) != 0 || bad) {
		remove(tmp);
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "write failed (%s)",
				     errno ? strerror(errno) : "I/O error");
	}
	if (rename(tmp, path) != 0) {
		int e = errno;
		remove(tmp);
		return pmm_error_set(err, PMM_EIO, path, 0, 0, "cannot rename %s into place (%s)", tmp,
				     strerror(e));
	}
	return PMM_OK;
}

static int logged(const pmm_synth_plan *p, int id)
{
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
};

static size_t write_rows(FILE *f, const pmm_synth_plan *p, double *const ch[PMM_CH_COUNT],
			 size_t n)
{
	char line[64 * NLOG];
	size_t bytes = 0;
	for (size_t i = 0; i < n; i++) {
		size_t k = 0;
		for (size_t j = 0; j < NLOG; j++) {
			int id = log_channels[j];
			if (!logged(p, id))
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
	FILE *f = open_tmp(path);
	if (!f) {
		free(buf);
		return pmm_error_set(w->err, PMM_EIO, path, 0, 0, "cannot write (%s)", strerror(errno));
	}
	char head[1024];
	size_t k = (size_t)snprintf(head, sizeof head, "# pmm synth: run %s, mode %c (%s), model %s\n",
				    r->id, r->motion.mode, pmm_mode_name(r->motion.mode), w->label);
	for (size_t j = 0; j < NLOG; j++)
		if (logged(p, log_channels[j]))
			k += (size_t)snprintf(head + k, sizeof head - k, "%s%s", j ? "," : "",
					      column(p, log_channels[j]));
	k += (size_t)snprintf(head + k, sizeof head - k, "\n");
	fputs(head, f);
	w->sum.nbytes += k + write_rows(f, p, ch, r->nsamples);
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
	switch (m->mode) {
	case 'A': snprintf(buf, size, "static drift %.4g deg; eta %.4g", m->drift / DEG, m->eta); break;
	case 'B': snprintf(buf, size, "static rudder %.4g deg; eta %.4g", m->rudder / DEG, m->eta); break;
	case 'C': snprintf(buf, size, "pure sway v'a %.4g; omega' %.4g", m->sway_amplitude * w / U, w * L / U); break;
	case 'D':
		snprintf(buf, size, "yaw r'a %.4g (peak heading %.4g deg; strut %.4g m); drift %.4g deg; omega' %.4g",
			 atan(m->sway_amplitude * w / U) * w * L / U, atan(m->sway_amplitude * w / U) / DEG,
			 m->sway_amplitude, m->drift / DEG, w * L / U);
		break;
	case 'E':
		snprintf(buf, size, "combined v'a %.4g r'a %.4g; sway %.4g deg ahead of yaw; drift %.4g deg",
			 m->sway_amplitude * w / U, m->yaw_amplitude * w * L / U, m->phase / DEG, m->drift / DEG);
		break;
	default: snprintf(buf, size, "surge u'a %.4g; omega' %.4g", m->surge_amplitude * w / U, w * L / U); break;
	}
}

static void run_row(FILE *f, const pmm_synth_planned *r, double L)
{
	const pmm_synth_motion *m = &r->motion;
	char b[12][40], note[256];
	int dyn = pmm_mode_is_dynamic(m->mode);
	double yaw = m->mode == 'D' ? atan(m->sway_amplitude * m->omega / m->speed)
				    : m->mode == 'E' ? m->yaw_amplitude : 0;
	run_note(r, L, note, sizeof note);
	fprintf(f, "%s,runs/%s.csv,%c,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", r->id, r->id, m->mode,
		nominal(b[0], 40, r->h_T), nominal(b[1], 40, m->speed), nominal(b[2], 40, m->drift / DEG),
		nominal(b[3], 40, m->rudder / DEG), nominal(b[4], 40, m->eta),
		dyn ? nominal(b[5], 40, m->sway_amplitude) : "", dyn ? nominal(b[6], 40, yaw / DEG) : "",
		dyn ? nominal(b[7], 40, m->surge_amplitude) : "", dyn ? nominal(b[8], 40, m->omega) : "",
		note);
}

static int write_runs(struct writer *w, const pmm_synth_planned *run, size_t n)
{
	char path[2 * PMM_PATH_MAX];
	snprintf(path, sizeof path, "%s/runs.csv", w->dir);
	FILE *f = open_tmp(path);
	if (!f)
		return pmm_error_set(w->err, PMM_EIO, path, 0, 0, "cannot write (%s)", strerror(errno));
	fprintf(f, "# runs of '%s' (pmm synth): nominal values; the logs hold the motion itself\n",
		w->p->name);
	fprintf(f, "id,file,mode,h_T,speed [m/s],drift [deg],rudder [deg],eta,sway_amplitude [m],"
		   "yaw_amplitude [deg],surge_amplitude [m],frequency [rad/s],note\n");
	for (size_t i = 0; i < n; i++)
		run_row(f, &run[i], w->p->ship.lpp);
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
	static const int ids[] = {PMM_CH_SPEED, PMM_CH_SWAY, PMM_CH_YAW, PMM_CH_RUDDER,
				  PMM_CH_PROPELLER, PMM_CH_ETA, PMM_CH_X, PMM_CH_Y, PMM_CH_N};
	char b[40];
	for (int pass = 0; pass < 2; pass++) {
		const double *x = pass ? p->offset : p->noise;
		fprintf(f, "# %s (SI: m/s, m, rad, rps, N, N m):", pass ? "Zero offsets" : "Noise sd per sample");
		int any = 0;
		for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++)
			if (x[ids[i]] != 0) {
				fprintf(f, " %s %s", pmm_channel_key(ids[i]), nominal(b, sizeof b, x[ids[i]]));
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
		if (!c->mapped || !logged(p, log_channels[j]))
			continue;
		if (!any++)
			fprintf(f, "\n[channels]\n");
		double uf = 1.0;
		pmm_unit_factor(pmm_synth_channel_dimension(log_channels[j]), c->unit, &uf);
		fprintf(f, "%s = %s %s", pmm_channel_key(log_channels[j]), c->column, c->unit);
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
	FILE *f = open_tmp(path);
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
				pmm_error_set(w->err, PMM_EDATA, NULL, 0, 0,
					      "cannot compile the model's condition h/T %g Fn %g (%s)",
					      run[i].h_T, run[i].Fn, pmm_strerror(st));
				st = PMM_EDATA;
				break;
			}
			/* astern: the overlay's U0, the speed its coefficients refer to */
			const pmm_condition *cd = pmm_model_condition(
				m, run[i].overlay != PMM_MODEL_NO_OVERLAY ? run[i].overlay : run[i].condition);
			w->setup.model = c;
			w->setup.U0 = isfinite(cd->speed.value) ? cd->speed.value : w->p->speed;
			w->sum.nconditions++;
		}
		st = write_log(w, &run[i]);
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

int pmm_synth_write(const pmm_model *model, const char *model_label, const pmm_synth_plan *p,
		    const char *dir, pmm_synth_summary *sum, pmm_error *err)
{
	if (!model || !p || !dir || !*dir)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	pmm_synth_planned *run = NULL;
	size_t n = 0;
	int st = pmm_synth_expand(model, p, &run, &n, err);
	if (st != PMM_OK)
		return st;
	struct writer w = {.p = p, .dir = dir, .label = model_label ? model_label : "model", .err = err};
	w.setup.ship = campaign_ship(p);
	w.setup.include_inertia = p->include_inertia;
	w.setup.prop_rate = p->prop_rate;
	memcpy(w.setup.noise, p->noise, sizeof w.setup.noise);
	memcpy(w.setup.offset, p->offset, sizeof w.setup.offset);
	char runs_dir[2 * PMM_PATH_MAX];
	snprintf(runs_dir, sizeof runs_dir, "%s/runs", dir);
	st = make_dir(dir, err);
	if (st == PMM_OK)
		st = make_dir(runs_dir, err);
	if (st == PMM_OK) {
		/* campaign.ini is removed first and written last: a folder holding
		 * one is a complete campaign, never a half-regenerated mixture */
		char ini[2 * PMM_PATH_MAX];
		snprintf(ini, sizeof ini, "%s/campaign.ini", dir);
		if (remove(ini) != 0 && errno != ENOENT)
			st = pmm_error_set(err, PMM_EIO, ini, 0, 0, "cannot remove the old campaign file (%s)",
					   strerror(errno));
	}
	if (st == PMM_OK)
		st = write_logs(&w, model, run, n);
	if (st == PMM_OK)
		st = write_runs(&w, run, n);
	if (st == PMM_OK)
		st = write_campaign(&w, model, run, n);
	if (st == PMM_OK)
		st = read_back(&w, n);
	w.sum.nruns = n;
	if (sum)
		*sum = w.sum;
	free(run);
	return st;
}
