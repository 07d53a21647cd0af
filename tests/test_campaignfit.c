/* The whole-campaign fit against the truth it was simulated from.
 *
 * testdata/esso-osaka/campaign/ was sailed by pmm synth on the reference
 * model esso-osaka-exchanged.csv (Tables 3-5 as read) with sensor noise:
 * - every term whose true t ratio is clearly significant (|true / SE| >= 5,
 *   SE from the stage's full candidate fit) is selected; the linear
 *   derivatives (v, r, d) come back within 2 %, the others within 4 of their
 *   standard errors; the astern blocks (runs with the propeller reversed,
 *   Table 3's second X block) as one condition each, X alone;
 * - the Table-2 case: N in mode A at h/T 1.5 with the paper's six candidates
 *   selects the paper's model 4 (v, vn, v|v|);
 * - the joint and sequential procedures agree within their standard errors;
 * - without noise (and logs written exactly), every coefficient comes back
 *   to near machine precision (stated below). */
#include "check.h"
#include "tmpdir.h"

#include <pmm/campaignfit.h>
#include <pmm/structure.h>
#include <pmm/synth.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *CAMPAIGN = "testdata/esso-osaka/campaign/campaign.ini";
static const char *TRUTH = "testdata/esso-osaka/models/esso-osaka-exchanged.csv";

static int is_linear(const pmm_term *t)
{
	return pmm_term_degree(t) == 1 && pmm_term_accel_degree(t) == 0 && t->e[PMM_F_N] == 0 &&
	       t->e[PMM_F_U] == 0;
}

/* The stage of equation eq that had term t among its candidates, and the
 * column. */
static const pmm_fit_stage *stage_of(const pmm_fit_condition *fc, int eq, const pmm_term *t, size_t *col)
{
	for (int s = 0; s < fc->nstage[eq]; s++)
		for (size_t j = 0; j < fc->stage[eq][s].design->p; j++)
			if (pmm_term_equal(&fc->stage[eq][s].design->term[j], t)) {
				*col = j;
				return &fc->stage[eq][s];
			}
	return NULL;
}

static double full_se(const pmm_fit_stage *s, size_t col)
{
	const pmm_regress_result *f = s->sel->step[0].fit;
	size_t idx = 0;
	for (size_t j = 0; j < col; j++)
		idx += s->sel->step[0].in[j] ? 1 : 0;
	return s->sel->step[0].in[col] ? f->coef[idx].se : NAN;
}

static void against_truth(const pmm_campaign_fit *f, const pmm_model *truth)
{
	int checked = 0;
	for (size_t k = 0; k < f->ncond; k++) {
		const pmm_fit_condition *fc = &f->cond[k];
		size_t tk;
		if (pmm_model_find(truth, fc->h_T, fc->Fn, fc->regime, 1e-3, &tk) != PMM_OK) {
			CHECK(0, "no true condition h/T %g Fn %g regime %d", fc->h_T, fc->Fn, fc->regime);
			continue;
		}
		const pmm_condition *tc = pmm_model_condition(truth, tk);
		for (int eq = 0; eq < 3; eq++)
			for (size_t j = 0; j < tc->ncoef[eq]; j++) {
				const pmm_coef *tr = &tc->coef[eq][j];
				char name[64];
				pmm_term_string(&tr->term, name, sizeof name);
				size_t col;
				const pmm_fit_stage *s = stage_of(fc, eq, &tr->term, &col);
				if (!s || tr->value == 0)
					continue;
				double se = full_se(s, col);
				if (!(fabs(tr->value / se) >= 5))
					continue;
				const pmm_coef *fit = pmm_model_find_coef(f->model, fc->model_index, eq, &tr->term);
				CHECK(fit != NULL, "h/T %g %c'%s: true %.4g, |t| %.1f, not selected", fc->h_T, "XYN"[eq],
				      name, tr->value, fabs(tr->value / se));
				if (!fit)
					continue;
				checked++;
				if (is_linear(&tr->term))
					CHECK(fabs(fit->value / tr->value - 1) <= 0.02, "h/T %g %c'%s: %.5g vs true %.5g (2 %%)",
					      fc->h_T, "XYN"[eq], name, fit->value, tr->value);
				else
					CHECK(fabs(fit->value - tr->value) <= 4 * fit->se,
					      "h/T %g %c'%s: %.5g vs true %.5g, se %.2g", fc->h_T, "XYN"[eq], name, fit->value,
					      tr->value, fit->se);
			}
	}
	CHECK(checked >= 60, "%d significant terms checked", checked);
}

static void joint_vs_sequential(const pmm_campaign_fit *seq, const pmm_campaign_fit *joint)
{
	int compared = 0;
	for (size_t k = 0; k < seq->ncond; k++) {
		const pmm_condition *a = pmm_model_condition(seq->model, seq->cond[k].model_index);
		size_t jk;
		if (pmm_model_find(joint->model, a->h_T, a->Fn, a->regime, 1e-6, &jk) != PMM_OK) {
			CHECK(0, "joint lacks h/T %g", a->h_T);
			continue;
		}
		for (int eq = 0; eq < 3; eq++)
			for (size_t j = 0; j < a->ncoef[eq]; j++) {
				const pmm_coef *cs = &a->coef[eq][j];
				const pmm_coef *cj = pmm_model_find_coef(joint->model, jk, eq, &cs->term);
				if (!cj)
					continue;
				char name[64];
				pmm_term_string(&cs->term, name, sizeof name);
				double tol = 3 * sqrt(cs->se * cs->se + cj->se * cj->se);
				CHECK(fabs(cs->value - cj->value) <= tol, "h/T %g %c'%s: sequential %.5g, joint %.5g, tol %.2g",
				      a->h_T, "XYN"[eq], name, cs->value, cj->value, tol);
				compared++;
			}
	}
	CHECK(compared >= 60, "%d coefficients compared", compared);
}

static void table2_case(const pmm_campaign *c)
{
	pmm_term terms[6];
	size_t p;
	pmm_structure_parse_terms("v vn v|v| v|v|n vnn vvv", terms, 6, &p, NULL);
	pmm_design *d = pmm_design_new(PMM_EQ_N, terms, p);
	for (size_t i = 0; d && i < c->nrun; i++) {
		const pmm_run *r = &c->run[i];
		if (r->mode != 'A' || fabs(r->h_T - 1.5) > 1e-6)
			continue;
		pmm_run_result res;
		pmm_error e = {0};
		if (pmm_analysis_run(c, r, &res, &e) == PMM_OK && !res.flags)
			pmm_design_add_steady(d, &res, (int)i);
	}
	pmm_select_opts o;
	pmm_select_default(&o);
	o.method = PMM_SELECT_BACKWARD;
	o.intercept_col = -1;
	pmm_select_result *sel = NULL;
	pmm_error e = {0};
	int st = pmm_select(d, &o, &sel, &e);
	CHECK(st == PMM_OK, "select: %s", e.text);
	if (st == PMM_OK) {
		const pmm_select_step *ch = &sel->step[sel->chosen];
		static const unsigned char model4[6] = {1, 1, 1, 0, 0, 0};
		CHECK(memcmp(ch->in, model4, 6) == 0, "chosen %d%d%d%d%d%d, expected model 4 (v vn v|v|)", ch->in[0],
		      ch->in[1], ch->in[2], ch->in[3], ch->in[4], ch->in[5]);
		const pmm_regress_result *full = sel->step[0].fit;
		int weak = 0;
		for (size_t j = 0; j < full->ncol; j++)
			weak += fabs(full->coef[j].t) < full->t_crit;
		CHECK(full->f > full->f_crit && full->r > 0.99 && weak >= 3,
		      "model 1: F %.4g FT %.3g R %.5f, %d weak terms", full->f, full->f_crit, full->r, weak);
	}
	pmm_select_result_free(sel);
	pmm_design_free(d);
}

/* Zero noise, exact logs, 8 harmonics in the analysis and a sampling rate
 * commensurate with the period: the describing functions are exact and the
 * harmonic fits are exact DFTs, so what remains is rounding, amplified by the
 * condition of the dynamic design (cubic cross terms beside the linear ones):
 * 1e-7 absolute, about 1e-6 of the coefficients, is what it reaches. */
/* Sails plan (tweak, when not NULL, changes it first) on the truth into a new
 * scratch folder dir and reads the campaign; NULL (said) on failure, dir[0]
 * '\0' when there is no folder to remove. */
static pmm_campaign *sail(const pmm_model *truth, const char *plan, const char *name, char *dir, size_t size,
			  void (*tweak)(pmm_synth_plan *))
{
	dir[0] = '\0';
	pmm_synth_plan *p = NULL;
	pmm_error e = {0};
	int st = pmm_synth_plan_read(plan, &p, &e);
	CHECK(st == PMM_OK, "plan %s: %s", plan, e.text);
	if (st != PMM_OK)
		return NULL;
	if (test_tmpdir_make(dir, size, name)) {
		CHECK(0, "scratch folder");
		pmm_synth_plan_free(p);
		dir[0] = '\0';
		return NULL;
	}
	if (tweak)
		tweak(p);
	pmm_synth_summary sum;
	st = pmm_synth_write(truth, TRUTH, p, dir, &sum, &e);
	CHECK(st == PMM_OK, "synth: %s", e.text);
	pmm_synth_plan_free(p);
	char path[300];
	snprintf(path, sizeof path, "%s/campaign.ini", dir);
	pmm_campaign *c = NULL;
	if (st == PMM_OK && pmm_campaign_read(path, &c, &e) != PMM_OK)
		CHECK(0, "campaign %s: %s", path, e.text);
	return c;
}

/* No noise, exact logs, one depth. */
static void noiseless_plan(pmm_synth_plan *p)
{
	pmm_synth_plan_scale_noise(p, 0.0);
	p->digits = 0;
	/* 200 samples a period: whole-period windows are then exact DFTs, and
	 * harmonics above the fitted ones cannot leak into them */
	p->rate = 200 * p->frequency / (2 * M_PI);
	p->all_depths = 0;
	p->depths.n = 1;
	p->depths.v[0] = 1.5;
	snprintf(p->analysis, sizeof p->analysis, "harmonics = 8\n");
}

static void noiseless(const pmm_model *truth)
{
	char dir[256];
	pmm_error e = {0};
	int st;
	pmm_campaign *c = sail(truth, "testdata/esso-osaka/plan.ini", "campaignfit", dir, sizeof dir, noiseless_plan);
	if (c) {
		pmm_campaign_fit_opts o;
		pmm_campaign_fit_default(&o);
		o.sel.method = PMM_SELECT_NONE;
		pmm_campaign_fit *f = NULL;
		st = pmm_campaign_fit_run(c, &o, &f, &e);
		CHECK(st == PMM_OK, "noiseless fit: %s", e.text);
		size_t tk;
		if (st == PMM_OK && pmm_model_find(truth, 1.5, 0.0655, PMM_REGIME_AHEAD, 1e-3, &tk) == PMM_OK) {
			const pmm_condition *tc = pmm_model_condition(truth, tk);
			double worst = 0;
			for (int eq = 0; eq < 3; eq++)
				for (size_t j = 0; j < tc->ncoef[eq]; j++) {
					const pmm_coef *tr = &tc->coef[eq][j];
					const pmm_coef *fit = pmm_model_find_coef(f->model, 0, eq, &tr->term);
					double v = fit ? fit->value : 0;
					/* relative to the equation's largest coefficient scale, 1e-2 */
					double err = fabs(v - tr->value) / 1e-2;
					if (err > worst)
						worst = err;
					char name[64];
					pmm_term_string(&tr->term, name, sizeof name);
					CHECK(err < 1e-5, "noiseless %c'%s: %.12g vs %.12g", "XYN"[eq], name, v, tr->value);
				}
			printf("noiseless fit: worst error %.3g (relative to 1e-2)\n", worst);
		}
		pmm_campaign_fit_free(f);
	}
	pmm_campaign_free(c);
	if (dir[0])
		test_tmpdir_done(dir);
}

/* The eta rule on a campaign (testdata/eta-alias/plan.ini: static drift at
 * eta = 1 only, static rudder at three etas): Y'v and N'v are kept, Y'v eta
 * and N'v eta leave with a note on the parent that the model file keeps
 * through a write and a read, byte for byte. */
static void eta_alias(const pmm_model *truth)
{
	char dir[256], path[300], back[300];
	pmm_error e = {0};
	int st = PMM_EDATA;
	pmm_campaign *c = sail(truth, "testdata/eta-alias/plan.ini", "campaignfit-eta", dir, sizeof dir, NULL);
	pmm_campaign_fit *f = NULL;
	if (c) {
		pmm_campaign_fit_opts o;
		pmm_campaign_fit_default(&o);
		st = pmm_campaign_fit_run(c, &o, &f, &e);
	}
	CHECK(st == PMM_OK, "eta-alias fit: %s", e.text);
	pmm_term v, vn;
	pmm_term_parse("v", &v, NULL);
	pmm_term_parse("vn", &vn, NULL);
	for (int eq = PMM_EQ_Y; f && eq <= PMM_EQ_N; eq++) {
		const pmm_coef *cv = pmm_model_find_coef(f->model, 0, eq, &v);
		CHECK(cv && !pmm_model_find_coef(f->model, 0, eq, &vn), "%c'v kept, %c'v eta not", "XYN"[eq], "XYN"[eq]);
		CHECK(cv && cv->note && !strcmp(cv->note, "includes vn: eta = 1 in the 10 runs that determine v"),
		      "%c'v note: %s", "XYN"[eq], cv && cv->note ? cv->note : "(none)");
	}
	snprintf(path, sizeof path, "%s/model.csv", dir);
	snprintf(back, sizeof back, "%s/back.csv", dir);
	pmm_model *m = NULL;
	if (f && pmm_model_write(f->model, path, &e) == PMM_OK && pmm_model_read(path, &m, &e) == PMM_OK &&
	    pmm_model_write(m, back, &e) == PMM_OK) {
		CHECK(test_same_file(path, back), "the model file with its notes round-trips");
		const pmm_coef *cv = pmm_model_find_coef(m, 0, PMM_EQ_Y, &v);
		pmm_select_eta_alias a;
		CHECK(cv && pmm_select_eta_note_parse(cv->note, 0, &a) == PMM_OK && pmm_term_equal(&a.child_term, &vn) &&
			      a.factor == 1.0 && a.nruns == 10,
		      "the note read back");
	} else {
		CHECK(0, "model write/read: %s", e.text);
	}
	pmm_model_free(m);
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
	if (dir[0])
		test_tmpdir_done(dir);
}

int main(void)
{
	pmm_model *truth = NULL;
	pmm_error e = {0};
	CHECK(pmm_model_read(TRUTH, &truth, &e) == PMM_OK, "%s", e.text);
	pmm_campaign *c = NULL;
	CHECK(pmm_campaign_read(CAMPAIGN, &c, &e) == PMM_OK, "%s", e.text);
	if (!truth || !c)
		return CHECK_DONE();
	pmm_campaign_fit_opts o;
	pmm_campaign_fit_default(&o);
	pmm_campaign_fit *seq = NULL, *joint = NULL;
	int st = pmm_campaign_fit_run(c, &o, &seq, &e);
	CHECK(st == PMM_OK, "sequential: %s", e.text);
	o.procedure = PMM_FIT_JOINT;
	st = pmm_campaign_fit_run(c, &o, &joint, &e);
	CHECK(st == PMM_OK, "joint: %s", e.text);
	if (seq) {
		size_t nastern = 0;
		for (size_t k = 0; k < seq->ncond; k++)
			if (seq->cond[k].regime == PMM_REGIME_ASTERN) {
				nastern++;
				/* the astern block: X alone, on its terms in eta */
				CHECK(seq->cond[k].nstage[0] == 1 && seq->cond[k].nstage[1] == 0 &&
					      seq->cond[k].nstage[2] == 0 && fabs(seq->cond[k].Fn - 0.0319) < 2e-4,
				      "astern condition h/T %g: stages %d %d %d, Fn %g", seq->cond[k].h_T,
				      seq->cond[k].nstage[0], seq->cond[k].nstage[1], seq->cond[k].nstage[2],
				      seq->cond[k].Fn);
			}
		CHECK(seq->ncond == 6 && nastern == 3, "%zu conditions (%zu astern), %zu runs left out",
		      seq->ncond, nastern, seq->nleft);
		against_truth(seq, truth);
	}
	if (joint)
		against_truth(joint, truth);
	if (seq && joint)
		joint_vs_sequential(seq, joint);
	table2_case(c);
	/* the shipped campaign's drift runs are at three etas: nothing folds */
	for (size_t k = 0; seq && k < seq->ncond; k++)
		for (int eq = 0; eq < 3; eq++)
			for (int s = 0; s < seq->cond[k].nstage[eq]; s++)
				CHECK(seq->cond[k].stage[eq][s].sel->n_eta_alias == 0, "h/T %g %c %s: %zu folded",
				      seq->cond[k].h_T, "XYN"[eq], seq->cond[k].stage[eq][s].name,
				      seq->cond[k].stage[eq][s].sel->n_eta_alias);
	eta_alias(truth);
	noiseless(truth);
	pmm_campaign_fit_free(seq);
	pmm_campaign_fit_free(joint);
	pmm_campaign_free(c);
	pmm_model_free(truth);
	return CHECK_DONE();
}
