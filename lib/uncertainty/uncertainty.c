/* The uncertainty of a campaign's derivatives through the whole chain: the
 * inputs stated in [uncertainty] are laid on the runs' logs (the channels
 * read once, pmm_run_log) and every affected run is analysed again and every
 * stage refitted on its chosen terms (pmm_campaign_fit_refit), for the
 * linear method (+-u per input, GUM 5.1 by central differences) and for the
 * Monte Carlo method (GUM Supplement 1: the bias inputs drawn). The
 * precision (type A) is computed in closed form from the stages' designs
 * (lib/uncertainty_prec.c), the draws in lib/uncertainty_mc.c.
 * docs/uncertainty.md §4 has the method. */
#include "uncertainty_private.h"
#include "parallel.h"

#include <pmm/condition.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void pmm_unc_opts_default(pmm_unc_opts *o)
{
	memset(o, 0, sizeof *o);
	o->ndraws = 1000;
	o->seed = 1;
	o->nthreads = 1;
	o->k = 2;
}

void unc_components(const pmm_run_result *r, double out[PMM_UNC_NCOMP])
{
	const pmm_component *c[3] = {&r->X, &r->Y, &r->N};
	for (int j = 0; j < 3; j++) {
		out[3 * j] = c[j]->mean;
		out[3 * j + 1] = c[j]->in;
		out[3 * j + 2] = c[j]->out;
	}
}

/* ---- the inputs laid on a run ---- */

/* The campaign and the perturbation of run i under input errors e[] (each in
 * its input's own basis: SI, or a fraction of the reading). */
static void apply(const unc_eng *E, size_t i, const double *e, pmm_campaign *cc,
		  pmm_run_perturbation *p)
{
	const pmm_run_result *r0 = &E->fit->run[i];
	memcpy(cc, E->c, sizeof *cc);
	memset(p, 0, sizeof *p);
	if (pmm_mode_is_dynamic(r0->mode))
		p->omega = r0->omega;
	pmm_ship *sh = &cc->ship;
	for (int id = 0; id < PMM_UNC_COUNT; id++) {
		const double x = e[id];
		if (x == 0)
			continue;
		const int rel = E->sp->in[id].basis == PMM_UNC_OF_READING;
		static const int force_ch[3] = {PMM_CH_X, PMM_CH_Y, PMM_CH_N};
		double amp;
		switch (id) {
		case PMM_UNC_X:
		case PMM_UNC_Y:
		case PMM_UNC_N:
			if (rel)
				p->gain[force_ch[id - PMM_UNC_X]] = x;
			else
				p->offset[force_ch[id - PMM_UNC_X]] = x;
			break;
		case PMM_UNC_SPEED:
			if (rel)
				p->gain[PMM_CH_SPEED] = x;
			else
				p->offset[PMM_CH_SPEED] = x;
			break;
		case PMM_UNC_SWAY_AMP:
		case PMM_UNC_YAW_AMP:
		case PMM_UNC_SURGE_AMP:
			amp = id == PMM_UNC_SWAY_AMP ? r0->sway_amp
			      : id == PMM_UNC_YAW_AMP ? r0->yaw_amp : r0->surge_amp;
			p->motion_gain[id - PMM_UNC_SWAY_AMP] = rel ? x : (amp > 0 ? x / amp : 0);
			break;
		case PMM_UNC_TIMING:
			p->force_delay = x;
			break;
		case PMM_UNC_LPP:
			sh->lpp = rel ? sh->lpp * (1 + x) : sh->lpp + x;
			break;
		case PMM_UNC_MASS:
			sh->mass = rel ? sh->mass * (1 + x) : sh->mass + x;
			break;
		case PMM_UNC_IZ:
			sh->iz = rel ? sh->iz * (1 + x) : sh->iz + x;
			break;
		case PMM_UNC_XG:
			sh->xg += x;
			break;
		case PMM_UNC_TEMPERATURE:
			sh->rho += E->drho_dt * x;
			break;
		case PMM_UNC_DRIFT:
			p->offset[PMM_CH_YAW] = x;
			break;
		case PMM_UNC_RUDDER:
			p->offset[PMM_CH_RUDDER] = x;
			break;
		default:
			break;
		}
	}
}

/* ---- workspaces ---- */

int unc_ws_new(const unc_eng *E, unc_ws **out)
{
	unc_ws *w = calloc(1, sizeof *w);
	if (!w)
		return PMM_ENOMEM;
	w->res = malloc((E->nrun ? E->nrun : 1) * sizeof *w->res);
	w->b = malloc((E->nall + 1) * sizeof *w->b);
	w->b2 = malloc((E->nall + 1) * sizeof *w->b2);
	w->cc = malloc(sizeof *w->cc);
	w->rows = calloc(E->ncond + 1, sizeof *w->rows);
	w->nrows = E->ncond;
	if (!w->res || !w->b || !w->b2 || !w->cc || !w->rows) {
		unc_ws_free(w);
		return PMM_ENOMEM;
	}
	memcpy(w->res, E->fit->run, E->nrun * sizeof *w->res);
	for (size_t k = 0; k < E->ncond; k++)
		if (E->nc[k] > 0 && pmm_campaign_fit_rows_new(E->c, E->fo, E->fit, k, E->fit->run, &w->rows[k], NULL) != PMM_OK) {
			unc_ws_free(w);
			return PMM_ENOMEM;
		}
	*out = w;
	return PMM_OK;
}

int unc_job_ws_new(void *user, void **ws)
{
	const unc_eng *const *E = user;
	unc_ws *w;
	int st = unc_ws_new(*E, &w);
	*ws = st == PMM_OK ? w : NULL;
	return st;
}

void unc_job_ws_free(void *ws)
{
	unc_ws_free(ws);
}

void unc_ws_free(unc_ws *w)
{
	if (!w)
		return;
	free(w->res);
	free(w->b);
	free(w->b2);
	free(w->cc);
	if (w->rows)
		for (size_t k = 0; k < w->nrows; k++)
			pmm_campaign_fit_rows_free(w->rows[k]);
	free(w->rows);
	free(w);
}

/* Puts the nominal results back where an evaluation changed them. */
void unc_restore(const unc_eng *E, unc_ws *w, long only_run)
{
	for (size_t i = 0; i < E->nrun; i++)
		if (E->used[i] && (only_run < 0 || (size_t)only_run == i)) {
			w->res[i] = E->fit->run[i];
			pmm_campaign_fit_rows_restore(w->rows[E->cond_of[i]], i);
		}
}

/* The pipeline under errors: common e[] for every run plus erun[i *
 * PMM_UNC_COUNT ..] for run i (erun may be NULL); only run only_run (and its
 * condition) when only_run >= 0. b receives the refitted coefficients of
 * the conditions evaluated (E's all-coefficient order); w->res the runs. */
int unc_eval(const unc_eng *E, unc_ws *w, const double *e, const double *erun, long only_run,
	     double *b, pmm_error *err)
{
	int st = PMM_OK;
	for (size_t i = 0; st == PMM_OK && i < E->nrun; i++) {
		if (!E->used[i] || (only_run >= 0 && (size_t)only_run != i))
			continue;
		double x[PMM_UNC_COUNT];
		for (int s = 0; s < PMM_UNC_COUNT; s++)
			x[s] = e[s] + (erun ? erun[i * PMM_UNC_COUNT + s] : 0);
		pmm_run_perturbation p;
		apply(E, i, x, w->cc, &p);
		st = pmm_analysis_run_log(w->cc, &E->c->run[i], E->log[i], &p, &w->res[i], err);
		if (st == PMM_OK && pmm_campaign_fit_rows_update(w->rows[E->cond_of[i]], &w->res[i], i) != PMM_OK)
			st = pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	}
	for (size_t k = 0; st == PMM_OK && k < E->ncond; k++) {
		if (E->nc[k] == 0 || (only_run >= 0 && E->cond_of[only_run] != k))
			continue;
		st = pmm_campaign_fit_rows_solve(w->rows[k], w->res, b + E->first[k], err);
	}
	return st;
}

/* ---- the linear method: +-u through the pipeline ---- */

typedef struct lin_task {
	int src;
	long run;      /* -1: the input common to all runs */
} lin_task;

typedef struct lin_ctx {
	const unc_eng *E;
	const lin_task *task;
	double **dall;     /* per bias input: nall half differences */
	double **drun;     /* per task of a per-run input: its condition's nc half differences */
	double **dcomp;    /* per input: nrun x PMM_UNC_NCOMP half differences */
	int *status;
} lin_ctx;
_Static_assert(offsetof(lin_ctx, E) == 0, "unc_job_ws_new reads the engine first");

/* One task: both signs, errors into *err (NULL in the threads). */
static int lin_one(const lin_ctx *L, unc_ws *w, size_t t, pmm_error *err)
{
	const unc_eng *E = L->E;
	const lin_task *T = &L->task[t];
	const double u = E->sp->in[T->src].u;
	double comp[2][PMM_UNC_NCOMP];
	size_t nr = E->nrun;
	double *dc = L->dcomp[T->src];
	int st = PMM_OK;
	for (int sgn = 0; st == PMM_OK && sgn < 2; sgn++) {
		double e[PMM_UNC_COUNT] = {0};
		e[T->src] = sgn == 0 ? u : -u;
		double *b = sgn == 0 ? w->b : w->b2;
		st = unc_eval(E, w, e, NULL, T->run, b, err);
		if (st != PMM_OK)
			break;
		for (size_t i = 0; i < nr; i++) {
			if (!E->used[i] || (T->run >= 0 && (size_t)T->run != i))
				continue;
			unc_components(&w->res[i], comp[sgn]);
			for (int c = 0; c < PMM_UNC_NCOMP; c++)
				dc[i * PMM_UNC_NCOMP + c] = sgn == 0 ? comp[0][c]
								     : (dc[i * PMM_UNC_NCOMP + c] - comp[1][c]) / 2;
		}
		unc_restore(E, w, T->run);
	}
	if (st != PMM_OK)
		return st;
	if (T->run < 0) {
		for (size_t j = 0; j < E->nall; j++)
			L->dall[T->src][j] = (w->b[j] - w->b2[j]) / 2;
	} else {
		size_t k = E->cond_of[T->run];
		for (size_t j = 0; j < E->nc[k]; j++)
			L->drun[t][j] = (w->b[E->first[k] + j] - w->b2[E->first[k] + j]) / 2;
	}
	return PMM_OK;
}

static int lin_task_fn(void *user, void *ws, size_t t)
{
	const lin_ctx *L = user;
	L->status[t] = lin_one(L, ws, t, NULL);
	return PMM_OK;
}

/* Runs every task on the threads; the first failing task (in task order)
 * is run again on this thread for its message. */
static int linear(const unc_eng *E, const pmm_unc_opts *o, lin_ctx *L, size_t ntask, pmm_error *err)
{
	pmm_parallel_job job = {.n = ntask, .chunk = 1, .nthreads = o->nthreads, .fn = lin_task_fn,
				.user = L, .ws_new = unc_job_ws_new, .ws_free = unc_job_ws_free};
	int st = pmm_parallel_run(&job, NULL);
	if (st != PMM_OK)
		return pmm_error_set(err, st, NULL, 0, 0, "the linear propagation could not run (%s)",
				     pmm_error_string(st));
	for (size_t t = 0; t < ntask; t++) {
		if (L->status[t] == PMM_OK)
			continue;
		unc_ws *w;
		if (unc_ws_new(E, &w) != PMM_OK)
			return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
		pmm_error e1 = {0};
		pmm_error_clear(&e1);
		int s1 = lin_one(L, w, t, &e1);
		unc_ws_free(w);
		const lin_task *T = &L->task[t];
		return pmm_error_set(err, s1 ? s1 : L->status[t], e1.file, e1.line, e1.column,
				     "%s moved by its uncertainty%s%s: %s", pmm_unc_name(T->src),
				     T->run >= 0 ? " in run " : "", T->run >= 0 ? E->c->run[T->run].id : "",
				     e1.text);
	}
	return PMM_OK;
}

/* ---- the engine's set-up ---- */

static void eng_free(unc_eng *E)
{
	if (E->log)
		for (size_t i = 0; i < E->nrun; i++)
			pmm_analysis_log_free(E->log[i]);
	free(E->log);
	free(E->used);
	free(E->cond_of);
	free(E->first);
	free(E->nc);
	if (E->cinfo)
		for (size_t k = 0; k < E->ncond; k++)
{
			free(E->cinfo[k].keep);
			free(E->cinfo[k].kept);
		}
	free(E->cinfo);
}

/* The conditions' coefficient layout, which runs the fit used, and their logs. */
static int eng_init(unc_eng *E, const pmm_campaign *c, const pmm_unc_spec *sp,
		    const pmm_campaign_fit_opts *fo, const pmm_campaign_fit *fit, pmm_error *err)
{
	memset(E, 0, sizeof *E);
	E->c = c;
	E->sp = sp;
	E->fo = fo;
	E->fit = fit;
	E->nrun = c->nrun;
	E->ncond = fit->ncond;
	size_t nr = E->nrun ? E->nrun : 1, nk = E->ncond ? E->ncond : 1;
	E->log = calloc(nr, sizeof *E->log);
	E->used = calloc(nr, 1);
	E->cond_of = calloc(nr, sizeof *E->cond_of);
	E->first = calloc(nk, sizeof *E->first);
	E->nc = calloc(nk, sizeof *E->nc);
	E->cinfo = calloc(nk, sizeof *E->cinfo);
	if (!E->log || !E->used || !E->cond_of || !E->first || !E->nc || !E->cinfo)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	for (size_t k = 0; k < E->ncond; k++) {
		E->first[k] = E->nall;
		E->nc[k] = pmm_campaign_fit_ncoef(fit, k);
		E->nall += E->nc[k];
		unc_cond *C = &E->cinfo[k];
		C->keep = malloc((E->nc[k] + 1) * sizeof *C->keep);
		C->kept = malloc((E->nc[k] + 1) * sizeof *C->kept);
		if (!C->keep || !C->kept)
			return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
		const pmm_fit_condition *fc = &fit->cond[k];
		size_t q = 0;
		for (int e = 0; e < 3; e++)
			for (int s = 0; s < fc->nstage[e]; s++) {
				const pmm_fit_stage *fs = &fc->stage[e][s];
				const pmm_regress_result *r = pmm_campaign_fit_stage_result(fs);
				for (size_t j = 0, idx = 0; j < fs->design->p; j++) {
					if (!fs->chosen[j])
						continue;
					const pmm_regress_coef *rc = &r->coef[idx++];
					if (!rc->aliased) {
						C->kept[C->nkeep] = (unc_coef){e, fs, j, rc};
						C->keep[C->nkeep++] = q;
					}
					q++;
				}
			}
	}
	for (size_t i = 0; i < c->nrun; i++) {
		const pmm_run_result *r = &fit->run[i];
		if (r->flags)
			continue;
		for (size_t k = 0; k < E->ncond; k++)
			if (E->nc[k] > 0 && pmm_condition_has_run(r, fit->cond[k].h_T, fit->cond[k].Fn)) {
				E->used[i] = 1;
				E->cond_of[i] = k;
				break;
			}
		if (!E->used[i])
			continue;
		int st = pmm_analysis_log_read(c, &c->run[i], &E->log[i], err);
		if (st != PMM_OK)
			return st;
	}
	return PMM_OK;
}

/* ---- the result ---- */

void pmm_unc_result_free(pmm_unc_result *r)
{
	if (!r)
		return;
	pmm_campaign_fit_free(r->fit);
	free(r->coef);
	free(r->run);
	if (r->cov)
		for (size_t k = 0; k < r->ncond; k++)
			free(r->cov[k]);
	free(r->cov);
	free(r->cond_first);
	free(r->cond_n);
	free(r);
}

/* Fills R's coefficients, run table and covariances from the linear
 * propagation, the precision P (per condition, nc x nc) and the draws. */
static int assemble(const unc_eng *E, const lin_ctx *L, const lin_task *task, size_t ntask,
		    double *const *P, const double *values, size_t ndraws, const double *prun,
		    pmm_unc_result *R)
{
	const pmm_campaign_fit *fit = E->fit;
	size_t nkeep = 0;
	for (size_t k = 0; k < E->ncond; k++)
		nkeep += E->cinfo[k].nkeep;
	R->coef = calloc(nkeep + 1, sizeof *R->coef);
	R->cond_first = calloc(E->ncond + 1, sizeof *R->cond_first);
	R->cond_n = calloc(E->ncond + 1, sizeof *R->cond_n);
	R->cov = calloc(E->ncond + 1, sizeof *R->cov);
	double *work = malloc((ndraws + 1) * sizeof *work);
	if (!R->coef || !R->cond_first || !R->cond_n || !R->cov || !work) {
		free(work);
		return PMM_ENOMEM;
	}
	R->ncond = E->ncond;
	for (size_t k = 0; k < E->ncond; k++) {
		const unc_cond *C = &E->cinfo[k];
		R->cond_first[k] = R->ncoef;
		R->cond_n[k] = C->nkeep;
		/* the estimable coefficients of the condition, in order */
		for (size_t a = 0; a < C->nkeep; a++) {
			const unc_coef *ch = &C->kept[a];
			const pmm_regress_coef *rc = ch->rc;
			const size_t qq = C->keep[a];
			pmm_unc_coef *u = &R->coef[R->ncoef++];
			u->cond = k;
			u->eq = ch->eq;
			snprintf(u->stage, sizeof u->stage, "%s", ch->stage->name);
			u->term = ch->stage->design->term[ch->j];
			u->value = rc->value;
			u->fit_se = rc->se;
			double bias2 = 0, run2 = 0;
			for (int src = 0; src < PMM_UNC_COUNT; src++) {
				const pmm_unc_input *in = &E->sp->in[src];
				if (!in->set || !(in->u > 0))
					continue;
				double v2 = 0;
				if (!in->per_run) {
					double d = L->dall[src][E->first[k] + qq];
					v2 = d * d;
					bias2 += v2;
				} else {
					for (size_t t = 0; t < ntask; t++)
						if (task[t].src == src && E->cond_of[task[t].run] == k) {
							double d = L->drun[t][qq];
							v2 += d * d;
						}
					run2 += v2;
				}
				u->contrib[src] = sqrt(v2);
			}
			u->bias = sqrt(bias2);
			u->per_run = sqrt(run2);
			u->precision = sqrt(fmax(P[k][qq * E->nc[k] + qq], 0));
			u->u = sqrt(bias2 + u->precision * u->precision);
			u->U = R->k * u->u;
			u->mc.name = u->mc.unit = "";
			u->mc.nominal = u->value;
			if (ndraws)
				pmm_mc_summarise(values + E->first[k] + qq, ndraws, E->nall, work, &u->mc);
		}
		/* the combined covariance: bias inputs' outer products plus P */
		size_t n = C->nkeep;
		if (n == 0)
			continue;
		double *cv = calloc(n * n, sizeof *cv);
		if (!cv) {
			free(work);
			return PMM_ENOMEM;
		}
		for (size_t a = 0; a < n; a++)
			for (size_t b = 0; b < n; b++) {
				size_t qa = C->keep[a], qb = C->keep[b];
				double v = P[k][qa * E->nc[k] + qb];
				for (int src = 0; src < PMM_UNC_COUNT; src++) {
					const pmm_unc_input *in = &E->sp->in[src];
					if (in->set && in->u > 0 && !in->per_run)
						v += L->dall[src][E->first[k] + qa] * L->dall[src][E->first[k] + qb];
				}
				cv[a * n + b] = v;
			}
		R->cov[k] = cv;
	}
	free(work);
	/* the runs' components */
	size_t nused = 0;
	for (size_t i = 0; i < E->nrun; i++)
		nused += E->used[i];
	R->run = calloc(nused + 1, sizeof *R->run);
	if (!R->run)
		return PMM_ENOMEM;
	for (size_t i = 0; i < E->nrun; i++) {
		if (!E->used[i])
			continue;
		pmm_unc_run *ur = &R->run[R->nrun++];
		ur->run = i;
		unc_components(&fit->run[i], ur->value);
		for (int c = 0; c < PMM_UNC_NCOMP; c++) {
			double b2 = 0;
			for (int src = 0; src < PMM_UNC_COUNT; src++) {
				const pmm_unc_input *in = &E->sp->in[src];
				if (!in->set || !(in->u > 0))
					continue;
				double d = L->dcomp[src][i * PMM_UNC_NCOMP + c];
				ur->contrib[c][src] = fabs(d);
				b2 += d * d;
			}
			ur->bias[c] = sqrt(b2);
			ur->precision[c] = prun[i * PMM_UNC_NCOMP + c];
			ur->u[c] = sqrt(b2 + ur->precision[c] * ur->precision[c]);
		}
	}
	return PMM_OK;
}

/* ---- the whole ---- */

typedef struct unc_bufs {
	lin_task *task;
	double *dall_mem, *drun_mem, *dcomp_mem;
	double *dall[PMM_UNC_COUNT], *dcomp[PMM_UNC_COUNT];
	double **drun;
	int *lstatus;
	double **P;
	double *prun;
	pmm_mc_source **prec;
	double *values;
	int *mstatus;
} unc_bufs;

static void bufs_free(unc_bufs *B, size_t ncond)
{
	free(B->task);
	free(B->dall_mem);
	free(B->drun_mem);
	free(B->dcomp_mem);
	free(B->drun);
	free(B->lstatus);
	if (B->P)
		for (size_t k = 0; k < ncond; k++)
			free(B->P[k]);
	free(B->P);
	free(B->prun);
	if (B->prec)
		for (size_t k = 0; k < ncond; k++)
			pmm_mc_source_free(B->prec[k]);
	free(B->prec);
	free(B->values);
	free(B->mstatus);
}

/* The task list: one task per bias input, one per run for a per-run input. */
static size_t make_tasks(const unc_eng *E, lin_task *task)
{
	size_t n = 0;
	for (int s = 0; s < PMM_UNC_COUNT; s++) {
		const pmm_unc_input *in = &E->sp->in[s];
		if (!in->set || !(in->u > 0))
			continue;
		if (!in->per_run) {
			if (task)
				task[n] = (lin_task){s, -1};
			n++;
			continue;
		}
		for (size_t i = 0; i < E->nrun; i++)
			if (E->used[i]) {
				if (task)
					task[n] = (lin_task){s, (long)i};
				n++;
			}
	}
	return n;
}

static int alloc_bufs(const unc_eng *E, const pmm_unc_opts *o, unc_bufs *B, size_t *ntask)
{
	memset(B, 0, sizeof *B);
	*ntask = make_tasks(E, NULL);
	size_t nt = *ntask ? *ntask : 1, nr = E->nrun ? E->nrun : 1, nk = E->ncond ? E->ncond : 1;
	size_t maxnc = 1;
	for (size_t k = 0; k < E->ncond; k++)
		if (E->nc[k] > maxnc)
			maxnc = E->nc[k];
	B->task = malloc(nt * sizeof *B->task);
	B->dall_mem = calloc(PMM_UNC_COUNT * (E->nall + 1), sizeof *B->dall_mem);
	B->drun_mem = calloc(nt * maxnc, sizeof *B->drun_mem);
	B->dcomp_mem = calloc(PMM_UNC_COUNT * nr * PMM_UNC_NCOMP, sizeof *B->dcomp_mem);
	B->drun = malloc(nt * sizeof *B->drun);
	B->lstatus = calloc(nt, sizeof *B->lstatus);
	B->P = calloc(nk, sizeof *B->P);
	B->prun = calloc(nr * PMM_UNC_NCOMP, sizeof *B->prun);
	B->prec = calloc(nk, sizeof *B->prec);
	B->values = malloc((o->ndraws * E->nall + 1) * sizeof *B->values);
	B->mstatus = calloc(o->ndraws + 1, sizeof *B->mstatus);
	if (!B->task || !B->dall_mem || !B->drun_mem || !B->dcomp_mem || !B->drun || !B->lstatus ||
	    !B->P || !B->prun || !B->prec || !B->values || !B->mstatus)
		return PMM_ENOMEM;
	make_tasks(E, B->task);
	for (int s = 0; s < PMM_UNC_COUNT; s++) {
		B->dall[s] = B->dall_mem + s * (E->nall + 1);
		B->dcomp[s] = B->dcomp_mem + s * nr * PMM_UNC_NCOMP;
	}
	for (size_t t = 0; t < nt; t++)
		B->drun[t] = B->drun_mem + t * maxnc;
	for (size_t k = 0; k < E->ncond; k++)
		if (!(B->P[k] = calloc(E->nc[k] * E->nc[k] + 1, sizeof *B->P[k])))
			return PMM_ENOMEM;
	return PMM_OK;
}

/* The precision of each condition as a covariance draw source. */
static int precision_sources(const unc_eng *E, unc_bufs *B, pmm_unc_result *R)
{
	for (size_t k = 0; k < E->ncond; k++) {
		const unc_cond *C = &E->cinfo[k];
		if (C->nkeep == 0)
			continue;
		pmm_error e1 = {0};
		if (pmm_mc_source_covariance(E->fit, k, &B->prec[k], &e1) != PMM_OK) {
			B->prec[k] = NULL;
			snprintf(R->note, sizeof R->note, "h/T %g: no precision draws (%s)", E->fit->cond[k].h_T,
				 e1.text);
			continue;
		}
		if (pmm_mc_source_ncoef(B->prec[k]) != C->nkeep)
			return PMM_EDATA;
		size_t n = C->nkeep;
		double *cv = malloc(n * n * sizeof *cv);
		if (!cv)
			return PMM_ENOMEM;
		for (size_t a = 0; a < n; a++)
			for (size_t b = 0; b < n; b++)
				cv[a * n + b] = B->P[k][C->keep[a] * E->nc[k] + C->keep[b]];
		int st = pmm_mc_source_set_covariance(B->prec[k], cv);
		free(cv);
		if (st != PMM_OK) {
			pmm_mc_source_free(B->prec[k]);
			B->prec[k] = NULL;
		}
	}
	return PMM_OK;
}

int pmm_uncertainty_run(const pmm_campaign *c, const pmm_unc_spec *spec,
			const pmm_campaign_fit_opts *fo, const pmm_unc_opts *o,
			pmm_unc_result **out, pmm_error *err)
{
	if (!c || !fo || !o || !out || !(o->k > 0) || o->nthreads > PMM_MAX_THREADS)
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0, "invalid arguments");
	*out = NULL;
	const pmm_unc_spec *sp = spec ? spec : &c->uncertainty;
	int st = pmm_unc_spec_check(sp, err);
	if (st != PMM_OK)
		return st;
	pmm_unc_result *R = calloc(1, sizeof *R);
	if (!R)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	R->k = o->k;
	R->spec = *sp;
	R->rho = c->ship.rho;
	R->rho_table = R->drho_dt = NAN;
	st = pmm_campaign_fit_run(c, fo, &R->fit, err);
	if (st != PMM_OK) {
		pmm_unc_result_free(R);
		return st;
	}
	unc_eng E;
	unc_bufs B;
	size_t ntask = 0;
	memset(&B, 0, sizeof B);
	st = eng_init(&E, c, sp, fo, R->fit, err);
	if (st == PMM_OK && !isnan(sp->temperature)) {
		double s = sp->water == PMM_WATER_SALT ? sp->salinity : 0;
		pmm_unc_water_density(sp->temperature, s, &R->rho_table, &R->drho_dt);
		E.drho_dt = R->drho_dt;
		R->u_rho = sp->in[PMM_UNC_TEMPERATURE].set ? fabs(R->drho_dt) * sp->in[PMM_UNC_TEMPERATURE].u : 0;
	}
	if (st == PMM_OK && (st = alloc_bufs(&E, o, &B, &ntask)) != PMM_OK)
		st = pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	if (st == PMM_OK)
		st = unc_precision(&E, B.P, B.prun, &R->precision_method, &R->nrepeat_groups, err);
	lin_ctx L = {&E, B.task, B.dall, B.drun, B.dcomp, B.lstatus};
	if (st == PMM_OK)
		st = linear(&E, o, &L, ntask, err);
	if (st == PMM_OK && o->ndraws > 0) {
		st = precision_sources(&E, &B, R);
		if (st != PMM_OK)
			st = pmm_error_set(err, st, NULL, 0, 0, "the precision cannot be drawn (%s)", pmm_error_string(st));
	}
	mc_ctx M = {&E, o, B.prec, B.values, B.mstatus};
	if (st == PMM_OK && o->ndraws > 0)
		st = unc_monte_carlo(&E, o, &M, R, err);
	if (st == PMM_OK && (st = assemble(&E, &L, B.task, ntask, B.P, B.values, R->ndraws, B.prun, R)) != PMM_OK)
		st = pmm_error_set(err, st, NULL, 0, 0, "out of memory");
	bufs_free(&B, E.ncond);
	eng_free(&E);
	if (st != PMM_OK) {
		pmm_unc_result_free(R);
		return st;
	}
	*out = R;
	return PMM_OK;
}

int pmm_unc_to_mc_source(const pmm_unc_result *r, size_t cond, pmm_mc_source *s, pmm_error *err)
{
	if (!r || !s || cond >= r->ncond || !r->cov[cond] ||
	    pmm_mc_source_method(s) != PMM_MC_COVARIANCE || pmm_mc_source_ncoef(s) != r->cond_n[cond])
		return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
				     "the draw source is not a covariance source of the same condition");
	for (size_t q = 0; q < r->cond_n[cond]; q++) {
		int eq;
		pmm_term t;
		pmm_mc_source_coef(s, q, &eq, &t, NULL, NULL);
		const pmm_unc_coef *u = &r->coef[r->cond_first[cond] + q];
		if (eq != u->eq || !pmm_term_equal(&t, &u->term))
			return pmm_error_set(err, PMM_EINVAL, NULL, 0, 0,
					     "the draw source's coefficient %zu is not the uncertainty's", q);
	}
	int st = pmm_mc_source_set_covariance(s, r->cov[cond]);
	if (st != PMM_OK)
		return pmm_error_set(err, st, NULL, 0, 0, "the combined covariance of condition %zu cannot be "
				     "factored (%s)", cond, pmm_error_string(st));
	return PMM_OK;
}
