/* libFuzzer harness of the runs list (the CSV named by [campaign] runs =,
 * read by lib/campaign.c through lib/csvtext.c): the input is runs.csv, read
 * through a fixed valid campaign file. A campaign read without error must
 * pass fuzz_check_campaign. */
#include "campaign_check.h"

static const char campaign_ini[] =
	"[campaign]\nname = fuzz\nruns = runs.csv\nforces_include_inertia = yes\n\n"
	"[ship]\nlpp = 8.125\nbeam = 1.325\ndraught = 0.545\nmass = 4875.7\n"
	"radius_of_gyration = 2.03\n\n[channels]\ntime = t s\nsway = y0 mm\nyaw = psi deg\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const char *ini;
	if (!ini)
		ini = fuzz_file(1, "campaign.ini", (const uint8_t *)campaign_ini,
				sizeof campaign_ini - 1);
	fuzz_file(0, "runs.csv", data, size);
	fuzz_read_campaign(ini);
	return 0;
}
