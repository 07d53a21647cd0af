/* libFuzzer harness of the campaign reader (lib/campaign.c, libinih): the
 * input is campaign.ini. Beside it lie a valid runs list (runs.csv) and a
 * run log, so that `runs = runs.csv` and relative file names lead somewhere.
 * A campaign read without error must pass fuzz_check_campaign. */
#include "campaign_check.h"

static const char runs_csv[] =
	"id,file,mode,h_T,speed [m/s],drift [deg],frequency [rad/s],sway_amplitude [m]\n"
	"A1,run.csv,A,11.9,0.5848,4,,\n"
	"C1,run.csv,C,11.9,0.5848,0,0.3768,0.2\n";
static const char run_csv[] = "time,U,y,psi,X,Y,N\n0,0.58,0,0,-1,2,3\n0.25,0.58,0,0,-1,2,3\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready;
	if (!ready) {
		fuzz_file(1, "runs.csv", (const uint8_t *)runs_csv, sizeof runs_csv - 1);
		fuzz_file(2, "run.csv", (const uint8_t *)run_csv, sizeof run_csv - 1);
		ready = 1;
	}
	const char *path = fuzz_file(0, "campaign.ini", data, size);
	fuzz_read_campaign(path);
	return 0;
}
