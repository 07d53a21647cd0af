/* The _name/_parse pairs of the public enums that the pmm program parses
 * (docs/cli.md spells the names users type): every value's name parses back
 * to the value, the names are the documented spellings in enum order, an
 * out-of-range value has no name and an unknown name or NULL parses to -1. */
#include "check.h"

#include <pmm/campaignfit.h>
#include <pmm/design.h>
#include <pmm/mc.h>
#include <pmm/plot.h>
#include <pmm/report.h>
#include <pmm/select.h>
#include <pmm/sim.h>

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
		{"row kind", pmm_design_rows_kind_name, pmm_design_rows_kind_parse, PMM_ROWS_KIND_COUNT, rows_kinds,
		 NULL, NULL},
	};
	for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++)
		check_pair(&pairs[i]);
	/* the values the enums had before they were named: files and options keep them */
	CHECK(PMM_REPORT_TEXT == 0 && PMM_REPORT_CSV == 2, "report format values moved");
	CHECK(PMM_FIT_SEQUENTIAL == 0 && PMM_FIT_JOINT == 1, "procedure values moved");
	CHECK(PMM_SIM_RK8PD == 0 && PMM_SIM_RKCK == 2, "stepper values moved");
	return CHECK_DONE();
}
