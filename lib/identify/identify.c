/* Output-error identification: the residuals of whole replays (and of trial
 * measures) weighted by their channels' standard deviations, the prior's
 * residuals beside them, minimised by GSL's trust-region Levenberg-Marquardt
 * over coefficients scaled by their prior standard errors; then the
 * covariance, correlations, the share of each coefficient's information that
 * the data carry, and the warnings that follow from them (docs/identify.md). */
#include <pmm/identify.h>

#include <pmm/model.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NCH 6       /* residual channels per sample: psi, r, u, v, x, y */
#define FAILED 1e3  /* the residual of a run that failed: a step to refuse */

void pmm_identify_opts_default(pmm_identify_opts *o)
{
	memset(o, 0, sizeof *o);
	o->sd_psi = 0.1 * M_PI / 180.0;
	o->sd_r = 0.01 * M_PI / 180.0;
	o->sd_uv = 0.02;
	o->sd_xy = 2.0;
	o->max_iter = 50;
	o->rtol = 1e-10;
}

int pmm_identify_parse_terms(const char *text, pmm_identify_opts *o, pmm_error *err)
{
	char buf[1024];
	snprintf(buf, sizeof buf, "%s", text ? text : "");
	o->nterm = 0;
	for (char *save = NULL, *tok = strtok_r(buf, " ,\t", &save); tok; tok = strtok_r(NULL, " ,\t", &save)) {
		int eq = tok[0] == 'X' ? PMM_EQ_X : tok[0] == 'Y' ? PMM_EQ_Y : tok[0] == 'N' ? PMM_EQ_N : -1;
		if (eq < 0 || tok[1] != ':')
			return pmm_error_set(err, PMM_EPARSE, NULL, 0, 0,
					     "term '%s': expected EQUATION:TERM, e.g. N:r or Y:vvr", tok);
		if (o->nterm == PMM_IDENTIFY_MAX_TERMS)
			return pmm_error_set(err, PMM_EPARSE, NULL, 0, 0, "at most %d terms", PMM_IDENTIFY_MAX_TERMS);
		pmm_error te = {0};
		if (pmm_term_parse(tok + 2, &o->term[o->nterm], &te) != PMM_OK)
			return pmm_error_set(err, PMM_EPARSE, NULL, 0, 0, "term '%s': %s", tok, te.text);
		o->eq[o->nterm++] = eq;
	}
	if (!o->nterm)
		return pmm_error_set(err, PMM_EPARSE, NULL, 0, 0, "no terms: give e.g. \"N:r N:v Y:v\"");
	return PMM_OK;
}

void pmm_identify_result_free(pmm_identify_result *r)
{
	if (!r)
		return;
	free(r->corr);
	free(r->before);
	free(r->after);
	free(r->trial_before);
	free(r->trial_after);
	memset(r, 0, sizeof *r);
}

typedef struct ctx {
	pmm_model *w;               /* the working copy, condition 0 */
	const pmm_identify_opts *o;
	pmm_sim_config cfg;
	const pmm_record *const *rec;
	size_t nrec;
	const pmm_identify_trial *tr;
	size_t ntrial;
	size_t p, ndata, n;         /* coefficients, data residuals, all residuals */
	double b0[PMM_IDENTIFY_MAX_TERMS], s[PMM_IDENTIFY_MAX_TERMS], se0[PMM_IDENTIFY_MAX_TERMS];
	/* the prior: means, the lower Cholesky factor L of its covariance
	 * (L L' = cov) and its information in the scaled coefficients,
	 * S cov^-1 S with S = diag(s) */
	double bp[PMM_IDENTIFY_MAX_TERMS];
	double L[PMM_IDENTIFY_MAX_TERMS * PMM_IDENTIFY_MAX_TERMS];
	double Px[PMM_IDENTIFY_MAX_TERMS * PMM_IDENTIFY_MAX_TERMS];
	pmm_replay rp;              /* reused */
	gsl_vector *fx, *xlast;     /* the last f and its x, for the Jacobian */
	int have_last;
} ctx;

static int set_coefs(ctx *c, const gsl_vector *x)
{
	for (size_t j = 0; j < c->p; j++) {
		pmm_coef cf = { .term = c->o->term[j], .value = c->b0[j] + c->s[j] * gsl_vector_get(x, j),
				.se = NAN, .t = NAN, .source = PMM_SOURCE_FITTED };
		int st = pmm_model_set_coef(c->w, 0, c->o->eq[j], &cf);
		if (st)
			return st;
	}
	return PMM_OK;
}

static double weigh(double d, double sd)
{
	return sd > 0.0 && isfinite(d) ? d / sd : 0.0;
}

/* The residuals of one replay into f[0 .. n*NCH). */
static void record_resid(const ctx *c, const pmm_record *rec, const pmm_replay *r, int ok, double *f)
{
	const pmm_identify_opts *o = c->o;
	for (size_t i = 0; i < rec->n; i++) {
		double *g = f + i * NCH;
		if (!ok || i >= r->n) {
			for (int k = 0; k < NCH; k++)
				g[k] = FAILED;
			continue;
		}
		const pmm_sim_sample *p = &r->pred[i];
		const double *const *ch = (const double *const *)rec->ch;
		g[0] = ch[PMM_REC_PSI] ? weigh(p->psi - ch[PMM_REC_PSI][i], o->sd_psi) : 0.0;
		g[1] = ch[PMM_REC_R] ? weigh(p->r - ch[PMM_REC_R][i], o->sd_r) : 0.0;
		g[2] = weigh(p->u - ch[PMM_REC_U][i], o->sd_uv);
		g[3] = ch[PMM_REC_V] ? weigh(p->v - ch[PMM_REC_V][i], o->sd_uv) : 0.0;
		g[4] = ch[PMM_REC_X] ? weigh(p->x - ch[PMM_REC_X][i], o->sd_xy) : 0.0;
		g[5] = ch[PMM_REC_Y] ? weigh(p->y - ch[PMM_REC_Y][i], o->sd_xy) : 0.0;
	}
}

/* All residuals at the current coefficients; the replays' error measures
 * into errs (per record) and the trial predictions into pred when given. */
static int residuals(ctx *c, double *f, pmm_replay_error (*errs)[PMM_RQ_COUNT], double *pred)
{
	pmm_sim_ship *ship = NULL;
	int st = pmm_sim_ship_new(c->w, 0, &ship, NULL);
	if (st == PMM_ENOMEM)
		return st;
	size_t off = 0;
	for (size_t k = 0; k < c->nrec; k++) {
		int ok = 0;
		if (ship) {
			pmm_replay_free(&c->rp);
			int rs = pmm_replay_run(ship, &c->cfg, c->rec[k], &c->rp);
			if (rs == PMM_ENOMEM) {
				pmm_sim_ship_free(ship);
				return rs;
			}
			ok = rs == PMM_OK;
			if (errs)
				memcpy(errs[k], c->rp.err, sizeof errs[k]);
		}
		record_resid(c, c->rec[k], &c->rp, ok, f + off);
		off += c->rec[k]->n * NCH;
	}
	pmm_sim_result sr;
	pmm_sim_result_init(&sr);
	for (size_t k = 0; k < c->ntrial; k++) {
		const pmm_trial *t = c->tr[k].trial;
		double v = NAN;
		if (ship) {
			pmm_sim_ship_info in;
			pmm_sim_ship_get_info(ship, &in);
			pmm_sim_manoeuvre m;
			pmm_trials_manoeuvre(t, &in, &m);
			pmm_sim_config cf = c->cfg;
			cf.full_scale = 1;
			if (pmm_sim_run(ship, &cf, &m, &sr) == PMM_OK)
				v = pmm_trials_predicted(t, &sr);
		}
		if (pred)
			pred[k] = v;
		f[off++] = isfinite(v) ? (v - t->trial) / c->tr[k].sd : FAILED;
	}
	pmm_sim_result_free(&sr);
	pmm_sim_ship_free(ship);
	return PMM_OK;
}

static int f_cb(const gsl_vector *x, void *params, gsl_vector *fv)
{
	ctx *c = params;
	if (set_coefs(c, x))
		return GSL_EINVAL;
	if (residuals(c, fv->data, NULL, NULL))
		return GSL_ENOMEM;
	/* the prior, whitened: z = L^-1 (b - bp) by forward substitution, so
	 * that z'z = (b - bp)' cov^-1 (b - bp) */
	for (size_t j = 0; c->o->prior && j < c->p; j++) {
		double z = c->b0[j] + c->s[j] * gsl_vector_get(x, j) - c->bp[j];
		for (size_t k = 0; k < j; k++)
			z -= c->L[j * c->p + k] * gsl_vector_get(fv, c->ndata + k);
		gsl_vector_set(fv, c->ndata + j, z / c->L[j * c->p + j]);
	}
	gsl_vector_memcpy(c->xlast, x);
	gsl_vector_memcpy(c->fx, fv);
	c->have_last = 1;
	return GSL_SUCCESS;
}

/* Forward differences of whole replays (see the header for why). */
static int df_cb(const gsl_vector *x, void *params, gsl_matrix *J)
{
	ctx *c = params;
	const double h = 1e-4;
	gsl_vector *xp = gsl_vector_alloc(c->p), *fp = gsl_vector_alloc(c->n), *f0 = gsl_vector_alloc(c->n);
	if (!xp || !fp || !f0) {
		gsl_vector_free(xp);
		gsl_vector_free(fp);
		gsl_vector_free(f0);
		return GSL_ENOMEM;
	}
	int st = GSL_SUCCESS;
	int same = c->have_last;
	for (size_t j = 0; same && j < c->p; j++)
		same = gsl_vector_get(c->xlast, j) == gsl_vector_get(x, j);
	if (same)
		gsl_vector_memcpy(f0, c->fx);
	else
		st = f_cb(x, c, f0);
	for (size_t j = 0; !st && j < c->p; j++) {
		gsl_vector_memcpy(xp, x);
		gsl_vector_set(xp, j, gsl_vector_get(x, j) + h);
		st = f_cb(xp, c, fp);
		for (size_t i = 0; !st && i < c->n; i++)
			gsl_matrix_set(J, i, j, (gsl_vector_get(fp, i) - gsl_vector_get(f0, i)) / h);
	}
	gsl_vector_free(xp);
	gsl_vector_free(fp);
	gsl_vector_free(f0);
	return st;
}

static double chi2_data(const ctx *c, const double *f)
{
	double s = 0.0;
	for (size_t i = 0; i < c->ndata; i++)
		s += f[i] * f[i];
	return s;
}

/* The prior's Cholesky factor and scaled information: the covariance given
 * (o->prior_cov) or diag(se0^2). */
static int prior_setup(ctx *c, pmm_error *err)
{
	size_t p = c->p;
	const double *cov = c->o->prior_cov;
	for (size_t a = 0; cov && a < p; a++)
		for (size_t b = 0; b < a; b++)
			if (!isfinite(cov[a * p + b]) ||
			    fabs(cov[a * p + b] - cov[b * p + a]) > 1e-9 * sqrt(cov[a * p + a] * cov[b * p + b]))
				return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
						     "the prior's covariance is not symmetric (entries %zu,%zu and %zu,%zu)",
						     a + 1, b + 1, b + 1, a + 1);
	gsl_matrix *A = gsl_matrix_alloc(p, p);
	if (!A)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	for (size_t a = 0; a < p; a++)
		for (size_t b = 0; b < p; b++)
			gsl_matrix_set(A, a, b, cov ? cov[a * p + b] : a == b ? c->se0[a] * c->se0[a] : 0.0);
	int gs = gsl_linalg_cholesky_decomp1(A);
	if (gs) {
		gsl_matrix_free(A);
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "the prior's covariance is not positive definite (two coefficients perfectly "
				     "correlated in the PMM fit?): identify fewer of them");
	}
	for (size_t a = 0; a < p; a++)
		for (size_t b = 0; b < p; b++)
			c->L[a * p + b] = b <= a ? gsl_matrix_get(A, a, b) : 0.0;
	gsl_linalg_cholesky_invert(A);
	for (size_t a = 0; a < p; a++)
		for (size_t b = 0; b < p; b++)
			c->Px[a * p + b] = c->s[a] * gsl_matrix_get(A, a, b) * c->s[b];
	gsl_matrix_free(A);
	return PMM_OK;
}

static int setup(ctx *c, const pmm_model *m, size_t cond, pmm_identify_result *res, pmm_error *err)
{
	const pmm_identify_opts *o = c->o;
	c->p = o->nterm;
	res->nterm = o->nterm;
	int st = pmm_model_copy_condition(m, cond, &c->w);
	if (st)
		return pmm_error_set(err, st, NULL, 0, 0, "cannot copy the model condition");
	for (size_t j = 0; j < c->p; j++) {
		const pmm_coef *cf = pmm_model_find_coef(m, cond, o->eq[j], &o->term[j]);
		char name[PMM_TERM_TEXT_MAX];
		pmm_term_string(&o->term[j], name, sizeof name);
		if (!cf)
			return pmm_error_set(err, PMM_ENOTFOUND, NULL, 0, 0,
					     "%c'%s is not in the model condition: identification adjusts existing "
					     "coefficients", "XYN"[o->eq[j]], name);
		c->b0[j] = res->b0[j] = cf->value;
		c->bp[j] = res->bp[j] = o->prior && o->prior_mean ? o->prior_mean[j] : cf->value;
		c->se0[j] = res->se0[j] = cf->se;
		if (o->prior && o->prior_cov) {
			double v = o->prior_cov[j * c->p + j];
			if (!(v > 0.0) || !isfinite(v) || !isfinite(c->bp[j]))
				return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
						     "%c'%s: the prior's variance is %g (mean %g): expected a finite "
						     "variance > 0", "XYN"[o->eq[j]], name, v, c->bp[j]);
			c->se0[j] = res->se0[j] = sqrt(v);
			c->s[j] = c->se0[j];
			continue;
		}
		if (o->prior && !(cf->se > 0.0))
			return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
					     "%c'%s has no std_error in the model file: no prior for it (a model from "
					     "`pmm fit --all` has them; or identify without --prior)", "XYN"[o->eq[j]], name);
		c->s[j] = cf->se > 0.0 ? cf->se : fmax(0.1 * fabs(cf->value), 1e-6);
	}
	if (o->prior && (st = prior_setup(c, err)))
		return st;
	c->ndata = c->ntrial;
	for (size_t k = 0; k < c->nrec; k++)
		c->ndata += c->rec[k]->n * NCH;
	c->n = c->ndata + (o->prior ? c->p : 0);
	if (!c->ndata)
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0, "no observations: give records or trial measures");
	if (c->n < c->p)
		return pmm_error_set(err, PMM_EDATA, NULL, 0, 0,
				     "%zu observations for %zu coefficients: give more, or --prior", c->n, c->p);
	c->fx = gsl_vector_alloc(c->n);
	c->xlast = gsl_vector_alloc(c->p);
	res->nrec = c->nrec;
	res->ntrial = c->ntrial;
	res->corr = calloc(c->p * c->p, sizeof *res->corr);
	res->before = calloc(c->nrec ? c->nrec : 1, sizeof *res->before);
	res->after = calloc(c->nrec ? c->nrec : 1, sizeof *res->after);
	res->trial_before = calloc(c->ntrial ? c->ntrial : 1, sizeof(double));
	res->trial_after = calloc(c->ntrial ? c->ntrial : 1, sizeof(double));
	if (!c->fx || !c->xlast || !res->corr || !res->before || !res->after || !res->trial_before ||
	    !res->trial_after)
		return pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "out of memory");
	return PMM_OK;
}

/* Covariance, correlations, information shares and flags at the solution. */
static int statistics(ctx *c, const gsl_matrix *J, pmm_identify_result *res)
{
	size_t p = c->p;
	gsl_matrix *I = gsl_matrix_calloc(p, p), *C = gsl_matrix_alloc(p, p), *E = gsl_matrix_alloc(p, p);
	gsl_vector *ev = gsl_vector_alloc(p);
	gsl_eigen_symm_workspace *ws = gsl_eigen_symm_alloc(p);
	if (!I || !C || !E || !ev || !ws) {
		gsl_matrix_free(I);
		gsl_matrix_free(C);
		gsl_matrix_free(E);
		gsl_vector_free(ev);
		gsl_eigen_symm_free(ws);
		return PMM_ENOMEM;
	}
	/* the data's information J_d' J_d (rows of the data only) */
	gsl_matrix_const_view Jd = gsl_matrix_const_submatrix(J, 0, 0, c->ndata, p);
	gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1.0, &Jd.matrix, &Jd.matrix, 0.0, I);
	double imax = 0.0;
	for (size_t j = 0; j < p; j++)
		imax = fmax(imax, gsl_matrix_get(I, j, j));
	for (size_t j = 0; j < p; j++) {
		double id = gsl_matrix_get(I, j, j);
		double ip = c->o->prior ? c->Px[j * p + j] : 0.0;
		res->data_info[j] = c->o->prior ? id / (id + ip) : 1.0;
		if (c->o->prior ? res->data_info[j] < 0.01 : id <= 1e-12 * imax)
			res->flags[j] |= PMM_ID_UNINFORMED;
		if (c->o->prior && res->data_info[j] < 0.5)
			res->flags[j] |= PMM_ID_PRIOR_HEAVY;
	}
	/* the total information (with the prior) and its conditioning */
	gsl_matrix_memcpy(E, I);
	for (size_t a = 0; c->o->prior && a < p; a++)
		for (size_t b = 0; b < p; b++)
			*gsl_matrix_ptr(E, a, b) += c->Px[a * p + b];
	gsl_matrix_memcpy(C, E);
	gsl_eigen_symm(C, ev, ws);
	double lmin = INFINITY, lmax = 0.0;
	for (size_t j = 0; j < p; j++) {
		lmin = fmin(lmin, gsl_vector_get(ev, j));
		lmax = fmax(lmax, gsl_vector_get(ev, j));
	}
	res->cond = lmin > 0.0 ? lmax / lmin : INFINITY;
	res->near_singular = !(res->cond < 1e10);
	gsl_multifit_nlinear_covar(J, 0.0, C);
	for (size_t j = 0; j < p; j++)
		res->se[j] = c->s[j] * sqrt(gsl_matrix_get(C, j, j));
	for (size_t a = 0; a < p; a++)
		for (size_t b = 0; b < p; b++) {
			double r = gsl_matrix_get(C, a, b) / sqrt(gsl_matrix_get(C, a, a) * gsl_matrix_get(C, b, b));
			res->corr[a * p + b] = r;
			if (a != b && fabs(r) > 0.95)
				res->flags[a] |= PMM_ID_CORRELATED;
		}
	gsl_matrix_free(I);
	gsl_matrix_free(C);
	gsl_matrix_free(E);
	gsl_vector_free(ev);
	gsl_eigen_symm_free(ws);
	return PMM_OK;
}

static void ctx_free(ctx *c)
{
	pmm_replay_free(&c->rp);
	gsl_vector_free(c->fx);
	gsl_vector_free(c->xlast);
	pmm_model_free(c->w);
}

int pmm_identify_run(const pmm_model *m, size_t cond, const pmm_sim_config *cfg,
		     const pmm_record *const *rec, size_t nrec,
		     const pmm_identify_trial *trials, size_t ntrial,
		     const pmm_identify_opts *o, pmm_identify_result *res,
		     pmm_model **out_model, pmm_error *err)
{
	pmm_error_clear(err);
	if (!m || !cfg || !o || !res || (nrec && !rec) || (ntrial && !trials) || !o->nterm ||
	    o->nterm > PMM_IDENTIFY_MAX_TERMS)
		return PMM_EINVAL;
	memset(res, 0, sizeof *res);
	if (out_model)
		*out_model = NULL;
	for (size_t k = 0; k < ntrial; k++)
		if (!(trials[k].sd > 0.0) || !isfinite(trials[k].trial->trial))
			return pmm_error_set(err, PMM_EDATA, NULL, trials[k].trial->line, 0,
					     "trial %s: an observation needs a trial value and a standard deviation > 0",
					     trials[k].trial->measure);
	pmm_error_gsl_quiet();
	ctx c;
	memset(&c, 0, sizeof c);
	c.o = o;
	c.cfg = *cfg;
	c.cfg.rtol = o->rtol;
	c.cfg.record_dt = 0.0;
	c.rec = rec;
	c.nrec = nrec;
	c.tr = trials;
	c.ntrial = ntrial;
	int st = setup(&c, m, cond, res, err);
	gsl_vector *x = st ? NULL : gsl_vector_calloc(c.p);
	if (!st && !x)
		st = PMM_ENOMEM;
	/* before: the model as given */
	double *f = st ? NULL : malloc(c.n * sizeof *f);
	if (!st && !f)
		st = PMM_ENOMEM;
	if (!st && !(st = set_coefs(&c, x)) && !(st = residuals(&c, f, res->before, res->trial_before))) {
		res->chi2_before = chi2_data(&c, f);
		for (size_t i = 0; i < c.ndata && !st; i++)
			if (f[i] == FAILED)
				st = pmm_error_set(err, PMM_EDIVERGE, NULL, 0, 0,
						   "the model as given cannot sail every record and trial (a run diverged "
						   "or failed): identification needs a starting point that sails");
	}
	gsl_multifit_nlinear_workspace *w = NULL;
	if (!st) {
		gsl_multifit_nlinear_fdf fdf = { f_cb, df_cb, NULL, c.n, c.p, &c, 0, 0, 0 };
		gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
		prm.trs = gsl_multifit_nlinear_trs_lm;
		w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, c.n, c.p);
		if (!w || gsl_multifit_nlinear_init(x, &fdf, w))
			st = pmm_error_set(err, PMM_ENOMEM, NULL, 0, 0, "cannot set up the solver");
		int info = 0;
		if (!st) {
			int gs = gsl_multifit_nlinear_driver((size_t)o->max_iter, 1e-8, 1e-8, 1e-12, NULL, NULL, &info, w);
			res->converged = gs == GSL_SUCCESS;
			res->niter = gsl_multifit_nlinear_niter(w);
			gsl_vector_memcpy(x, gsl_multifit_nlinear_position(w));
		}
	}
	if (!st) {
		/* the Jacobian at the solution itself */
		gsl_matrix *J = gsl_matrix_alloc(c.n, c.p);
		st = J ? (df_cb(x, &c, J) ? PMM_ENOMEM : statistics(&c, J, res)) : PMM_ENOMEM;
		gsl_matrix_free(J);
	}
	if (!st && !(st = set_coefs(&c, x)) && !(st = residuals(&c, f, res->after, res->trial_after))) {
		res->nresid = c.ndata;
		res->chi2_after = chi2_data(&c, f);
		for (size_t j = 0; j < c.p; j++) {
			res->b[j] = c.b0[j] + c.s[j] * gsl_vector_get(x, j);
			res->moved[j] = c.se0[j] > 0.0 ? (res->b[j] - c.bp[j]) / c.se0[j] : NAN;
			pmm_coef cf = { .term = o->term[j], .value = res->b[j], .se = res->se[j],
					.t = res->b[j] / res->se[j], .source = PMM_SOURCE_FITTED,
					.note = "identified from free-running records or trial measures (pmm identify)" };
			pmm_model_set_coef(c.w, 0, o->eq[j], &cf);
		}
		if (out_model) {
			*out_model = c.w;
			c.w = NULL;
		}
	}
	gsl_multifit_nlinear_free(w);
	gsl_vector_free(x);
	free(f);
	ctx_free(&c);
	if (st)
		pmm_identify_result_free(res);
	return st;
}
