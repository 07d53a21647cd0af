/* The _name/_parse pairs of the public enums that the pmm program parses
 * (docs/cli.md spells the names users type): every value's name parses back
 * to the value, the names are the documented spellings in enum order, an
 * out-of-range value has no name and an unknown name or NULL parses to -1.
 * The enums named for files and messages only (no _parse) keep the same
 * convention: a name for every value, NULL out of range. */
#include "check.h"

#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/design.h>
#include <pmm/mc.h>
#include <pmm/model.h>
#include <pmm/plot.h>
#include <pmm/replay.h>
#include <pmm/report.h>
#include <pmm/select.h>
#include <pmm/sensitivity.h>
#include <pmm/sim.h>
#include <pmm/term.h>
#include <pmm/units.h>

#include <string.h>

struct pair {
	const char *what;
	const char *(*name)(int);
	int (*parse)(const char *);
	int count;
	const char *const *spelling; /* the documented names, in enum order */
	const char *const *alias;    /* other accepted spellings, NULL-ended, or NULL */
	const int *alias_value;
};

static void check_pair(const struct pair *p)
{
	for (int v = 0; v < p->count; v++) {
		const char *n = p->name(v);
		CHECK(n != NULL, "%s: value %d has no name", p->what, v);
		if (!n)
			continue;
		CHECK(strcmp(n, p->spelling[v]) == 0, "%s: value %d is named '%s', documented '%s'", p->what, v, n,
		      p->spelling[v]);
		CHECK(p->parse(n) == v, "%s: '%s' parses to %d, not %d", p->what, n, p->parse(n), v);
	}
	CHECK(p->name(p->count) == NULL, "%s: value %d (out of range) has a name", p->what, p->count);
	CHECK(p->name(-1) == NULL, "%s: value -1 has a name", p->what);
	CHECK(p->parse("no-such-name") == -1, "%s: an unknown name parses", p->what);
	CHECK(p->parse("") == -1, "%s: the empty name parses", p->what);
	CHECK(p->parse(NULL) == -1, "%s: NULL parses", p->what);
	for (int i = 0; p->alias && p->alias[i]; i++)
		CHECK(p->parse(p->alias[i]) == p->alias_value[i], "%s: alias '%s' parses to %d, not %d", p->what,
		      p->alias[i], p->parse(p->alias[i]), p->alias_value[i]);
}

/* A name-only enum: the documented spelling of every value, none out of range. */
static void check_names(const char *what, const char *(*name)(int), int count, const char *const *spelling)
{
	for (int v = 0; v < count; v++) {
		const char *n = name(v);
		CHECK(n && strcmp(n, spelling[v]) == 0, "%s: value %d is named '%s', documented '%s'", what, v,
		      n ? n : "(none)", spelling[v]);
	}
	CHECK(name(count) == NULL, "%s: value %d (out of range) has a name", what, count);
	CHECK(name(-1) == NULL, "%s: value -1 has a name", what);
}

static const char *channel_key(int v)
{
	return pmm_campaign_channel_key((pmm_channel_id)v);
}

static const char *units_si(int v)
{
	return pmm_units_si((pmm_dimension)v);
}

static const char *dimension_name(int v)
{
	return pmm_units_dimension_name((pmm_dimension)v);
}

int main(void)
{
	static const char *const formats[] = {"text", "markdown", "csv", "latex"};
	static const char *const format_alias[] = {"md", "tex", NULL};
	static const int format_alias_value[] = {PMM_REPORT_MARKDOWN, PMM_REPORT_LATEX};
	static const char *const shows[] = {"values", "se", "t"};
	static const char *const methods[] = {"none", "backward", "forward", "stepwise", "subsets"};
	static const char *const crits[] = {"adjr2", "aic", "bic", "cp", "press"};
	static const char *const steppers[] = {"rk8pd", "rkf45", "rkck"};
	static const char *const mc_methods[] = {"covariance", "bootstrap"};
	static const char *const procedures[] = {"sequential", "joint"};
	static const char *const units[] = {"m", "km", "L"};
	static const char *const eqs[] = {"X", "Y", "N"};
	static const char *const sim_kinds[] = {"straight", "turn",  "zigzag", "spiral", "reverse-spiral",
						"stop",     "coast", "accel",  "pullout"};
	static const char *const fit_kinds[] = {"drift", "rudder", "sway", "yaw", "surge", "arm"};
	static const char *const man_kinds[] = {"track", "history", "zigzag", "spiral"};
	static const char *const etas[] = {"rate-speed", "rate", "rate-total"};
	static const char *const eta_alias[] = {"default", NULL};
	static const int eta_alias_value[] = {PMM_ETA_RATE_SPEED};
	static const char *const rows_kinds[] = {"harmonic", "rebuilt", "samples"};
	const struct pair pairs[] = {
		{"report format", pmm_report_format_name, pmm_report_format_parse, PMM_REPORT_FORMAT_COUNT, formats,
		 format_alias, format_alias_value},
		{"table show", pmm_report_show_name, pmm_report_show_parse, PMM_TABLE_SHOW_COUNT, shows, NULL, NULL},
		{"selection method", pmm_select_method_name, pmm_select_method_parse, PMM_SELECT_METHOD_COUNT,
		 methods, NULL, NULL},
		{"criterion", pmm_select_criterion_name, pmm_select_criterion_parse, PMM_CRIT_COUNT, crits, NULL,
		 NULL},
		{"stepper", pmm_sim_stepper_name, pmm_sim_stepper_parse, PMM_SIM_STEPPER_COUNT, steppers, NULL, NULL},
		{"mc method", pmm_mc_method_name, pmm_mc_method_parse, PMM_MC_METHOD_COUNT, mc_methods, NULL, NULL},
		{"fit procedure", pmm_campaign_fit_procedure_name, pmm_campaign_fit_procedure_parse,
		 PMM_FIT_PROCEDURE_COUNT, procedures, NULL, NULL},
		{"length unit", pmm_plot_length_unit_name, pmm_plot_length_unit_parse, PMM_PLOT_UNIT_COUNT, units,
		 NULL, NULL},
		{"equation", pmm_term_eq_name, pmm_term_eq_parse, PMM_EQ_COUNT, eqs, NULL, NULL},
		{"manoeuvre", pmm_sim_kind_name, pmm_sim_kind_parse, PMM_SIM_KIND_COUNT, sim_kinds, NULL, NULL},
		{"fit plot", pmm_plot_fit_kind_name, pmm_plot_fit_kind_parse, PMM_PLOT_FIT_KIND_COUNT, fit_kinds,
		 NULL, NULL},
		{"manoeuvre plot", pmm_plot_man_kind_name, pmm_plot_man_kind_parse, PMM_PLOT_MAN_KIND_COUNT, man_kinds,
		 NULL, NULL},
		{"eta definition", pmm_sensitivity_eta_name, pmm_sensitivity_eta_parse, PMM_ETA_COUNT, etas, eta_alias,
		 eta_alias_value},
		{"row kind", pmm_design_rows_kind_name, pmm_design_rows_kind_parse, PMM_ROWS_KIND_COUNT, rows_kinds,
		 NULL, NULL},
	};
	for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++)
		check_pair(&pairs[i]);

	/* named for files and messages only */
	static const char *const eta_texts[] = {"(n/n0)(U0/u)", "n/n0", "(n/n0)(U0/U)"};
	static const char *const ranges[] = {"eta", "v", "r", "delta", "beta", "u"};
	static const char *const channels[] = {"time", "speed",     "sway",   "sway_velocity", "yaw", "yaw_rate",
					       "rudder", "propeller", "eta",    "X",             "Y",   "N"};
	static const char *const records[] = {"time", "rudder", "propeller", "rate", "u", "v", "r", "psi", "x", "y"};
	static const char *const si[] = {"s", "m", "rad", "m/s", "rad/s", "rad/s", "rps", "N", "N*m", "kg", "kg*m^2",
					 "kg/m^3", "-"};
	static const char *const dims[] = {"time",           "length", "angle",  "speed", "angular rate",
					   "angular frequency", "propeller rate", "force", "moment", "mass",
					   "moment of inertia", "density", "dimensionless number"};
	check_names("eta text", pmm_sensitivity_eta_text, PMM_ETA_COUNT, eta_texts);
	check_names("tested range", pmm_model_range_name, PMM_RANGE_COUNT, ranges);
	check_names("channel key", channel_key, PMM_CH_COUNT, channels);
	check_names("record channel key", pmm_replay_record_channel_key, PMM_REC_COUNT, records);
	check_names("SI unit", units_si, PMM_Q_COUNT, si);
	check_names("quantity", dimension_name, PMM_Q_COUNT, dims);
	/* the swept parameters, and the model as it is (-1) */
	static const char *const params[] = {"radius of gyration k/L", "x'G", "rudder rate", "eta definition"};
	for (int v = 0; v < PMM_SENS_PARAMS; v++) {
		const char *n = pmm_sensitivity_param_name(v);
		CHECK(n && !strcmp(n, params[v]), "sensitivity parameter %d is named '%s'", v, n ? n : "(none)");
	}
	CHECK(pmm_sensitivity_param_name(PMM_SENS_BASE) && !strcmp(pmm_sensitivity_param_name(PMM_SENS_BASE), "baseline"),
	      "the baseline is not named 'baseline'");
	CHECK(pmm_sensitivity_param_name(PMM_SENS_PARAMS) == NULL && pmm_sensitivity_param_name(-2) == NULL,
	      "an out-of-range sensitivity parameter has a name");
	/* the values the enums had before they were named: files and options keep them */
	CHECK(PMM_REPORT_TEXT == 0 && PMM_REPORT_CSV == 2, "report format values moved");
	CHECK(PMM_FIT_SEQUENTIAL == 0 && PMM_FIT_JOINT == 1, "procedure values moved");
	CHECK(PMM_SIM_RK8PD == 0 && PMM_SIM_RKCK == 2, "stepper values moved");
	return CHECK_DONE();
}
