/* The names of the selection methods and criteria (select.h), as the
 * options of `pmm fit` spell them. */
#include <pmm/select.h>

#include "names.h"

static const char *const method_names[PMM_SELECT_METHOD_COUNT] = {
	[PMM_SELECT_NONE] = "none",         [PMM_SELECT_BACKWARD] = "backward", [PMM_SELECT_FORWARD] = "forward",
	[PMM_SELECT_STEPWISE] = "stepwise", [PMM_SELECT_SUBSETS] = "subsets"};

static const char *const criterion_names[PMM_CRIT_COUNT] = {
	[PMM_CRIT_ADJ_R2] = "adjr2", [PMM_CRIT_AIC] = "aic",     [PMM_CRIT_BIC] = "bic",
	[PMM_CRIT_CP] = "cp",        [PMM_CRIT_PRESS] = "press"};

PMM_NAME_PAIR(pmm_select_method_parse, pmm_select_method_name, method_names, PMM_SELECT_METHOD_COUNT)

PMM_NAME_PAIR(pmm_select_criterion_parse, pmm_select_criterion_name, criterion_names, PMM_CRIT_COUNT)
