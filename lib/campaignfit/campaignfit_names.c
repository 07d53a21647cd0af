/* The names of the campaign fit's procedures (campaignfit.h), as the
 * --procedure option of pmm fit, identify, mc, remedies and uncertainty
 * spells them. */
#include <pmm/campaignfit.h>

#include "names.h"

static const char *const procedure_names[PMM_FIT_PROCEDURE_COUNT] = {
	[PMM_FIT_SEQUENTIAL] = "sequential", [PMM_FIT_JOINT] = "joint"};

PMM_NAME_PAIR(pmm_campaign_fit_procedure_parse, pmm_campaign_fit_procedure_name, procedure_names, PMM_FIT_PROCEDURE_COUNT)
