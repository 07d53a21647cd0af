/* The pmm program: dispatches `pmm <command> ...` to one file per command. */
#include "commands.h"

#include <pmm/pmm.h>
#include <malloc.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

static const struct pmm_command commands[] = {
	{"harmonics", "first-harmonic and steady analysis of a PMM campaign", cmd_harmonics},
	{"check", "dry run of a campaign: how every channel of every run resolves, all problems at once", cmd_check},
	{"fit", "least squares with statistics, term selection, Table-2 reports; --all: Tables 3-5 and the model file", cmd_fit},
	{"table", "coefficient tables (Tables 3-5) of a model file; interpolation in depth", cmd_table},
	{"synth", "simulate a PMM campaign (modes A-H) on a model, with known truth", cmd_synth},
	{"sim", "simulate manoeuvres (turning circle, zig-zag, spiral, stopping ...) with a model", cmd_sim},
	{"verify", "simulate trial manoeuvres and compare with the trial values", cmd_verify},
	{"replay", "sail a free-running record's rudder and propeller history and compare with the measured one", cmd_replay},
	{"identify", "adjust chosen coefficients to free-running records or trial measures (output error, PMM fit as prior)", cmd_identify},
	{"mc", "Monte Carlo confidence of predicted manoeuvres from a campaign fit (covariance or bootstrap)", cmd_mc},
	{"remedies", "collinearity remedies: ridge (GCV) and truncated SVD beside the selected model, and their manoeuvres", cmd_remedies},
	{"uncertainty", "bias and precision of every derivative and harmonic component (ISO GUM, ITTC), linear and Monte Carlo", cmd_uncertainty},
	{"sensitivity", "sweeps of I'z, x'G, rudder rate and eta definition: how the manoeuvres move", cmd_sensitivity},
	{"plot", "figures (SVG, PDF, PNG) of fits and manoeuvres from the other commands' CSV", cmd_plot},
};

static void usage(FILE *f)
{
	fprintf(f, "Usage: pmm <command> [options] [arguments]\n"
		   "       pmm --help | --version\n\nCommands:\n");
	for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
		fprintf(f, "  %-12s %s\n", commands[i].name, commands[i].summary);
	fprintf(f, "\n`pmm <command> --help` describes each command.\n");
}

int main(int argc, char **argv)
{
	pmm_error_gsl_quiet();
	/* A file-size limit (ulimit -f) is then a write error (EFBIG) that every
	 * writer reports and cleans up after, not a kill that leaves a .tmp. */
	signal(SIGXFSZ, SIG_IGN);
	/* Runs are read one after another into buffers of similar size: keep
	 * freed memory for the next run instead of returning it to the kernel
	 * and faulting fresh pages in again (a fifth of the time of a large
	 * campaign went to page faults). */
	mallopt(M_MMAP_THRESHOLD, 256 << 20);
	mallopt(M_TRIM_THRESHOLD, 512 << 20);
	if (argc < 2) {
		usage(stderr);
		return 2;
	}
	if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
		usage(stdout);
		return pmm_cli_flush_stdout();
	}
	if (!strcmp(argv[1], "--version")) {
		printf("pmm %s\n", pmm_version());
		return pmm_cli_flush_stdout();
	}
	for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
		if (!strcmp(argv[1], commands[i].name))
			return commands[i].run(argc - 1, argv + 1);
	fprintf(stderr, "pmm: unknown command '%s'\nTry 'pmm --help'.\n", argv[1]);
	return 2;
}
