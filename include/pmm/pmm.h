/* pmm/pmm.h: all of libpmm's public headers. */
#ifndef PMM_PMM_H
#define PMM_PMM_H

#include <pmm/version.h>
#include <pmm/error.h>
#include <pmm/regress.h>
#include <pmm/select.h>
#include <pmm/term.h>
#include <pmm/model.h>
#include <pmm/synth.h>
#include <pmm/sim.h>
#include <pmm/trials.h>
#include <pmm/mc.h>
#include <pmm/shrink.h>
#include <pmm/sensitivity.h>
#include <pmm/plot.h>
#include <pmm/units.h>
#include <pmm/number.h>
#include <pmm/series.h>
#include <pmm/mode.h>
#include <pmm/campaign.h>
#include <pmm/kinematics.h>
#include <pmm/harmonics.h>
#include <pmm/analysis.h>
#include <pmm/condition.h>
#include <pmm/structure.h>
#include <pmm/design.h>
#include <pmm/campaignfit.h>
#include <pmm/pureerror.h>
#include <pmm/report.h>
#include <pmm/interp.h>
#include <pmm/parallel.h>
#include <pmm/check.h>

#endif
