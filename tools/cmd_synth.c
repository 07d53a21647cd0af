/* pmm synth: sails a virtual PMM campaign on a model. Reads a model file and
 * a test plan, writes a campaign folder (campaign.ini, runs.csv, one log per run in runs/)
 * that pmm harmonics and the later stages read unchanged, and prints one
 * summary line on stderr (it is not data). Thin over lib/synth*.c; the plan format is docs/synth.md. */
#include "commands.h"

#include <pmm/model.h>
#include <pmm/synth.h>

#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
	"Usage: pmm synth [OPTIONS] MODEL PLAN -o DIR\n"
	"Simulate the PMM tests of a test plan (modes A-H, docs/synth.md) on the model\n"
	"in MODEL (a model file, docs/model-file.md) and write them as a campaign:\n"
	"DIR/campaign.ini, DIR/runs.csv and one log per run in DIR/runs/, readable by\n"
	"`pmm harmonics DIR/campaign.ini`. The same model, plan and seed always give\n"
	"the same bytes.\n"
	"\n"
	"Options:\n"
	"  -o, --output DIR   the campaign folder: built whole in a new folder beside\n"
	"                     it and swapped in, so a failed or interrupted synth\n"
	"                     leaves the old campaign as it was; files of your own\n"
	"                     in DIR are kept, a folder of your own is refused\n"
	"  -s, --seed N       noise seed (a whole number), instead of the plan's\n"
	"  -n, --noise F      multiply every noise standard deviation of the plan by\n"
	"                     F >= 0 (0: no noise; zero offsets are kept)\n"
	"  -d, --depth H      only the condition at h/T = H instead of the plan's\n"
	"                     depths (may be repeated)\n"
	"  -q, --quiet        no summary line (on stderr)\n"
	"  -h, --help         this help\n"
	"\n"
	"Forces: the model's X', Y', N' at the mechanism's ship-axis state (prime system\n"
	"with U = the run's carriage speed, added-mass terms included) times\n"
	"1/2 rho U^2 L^2 (L^3 for N), less the rigid-body forces when the plan says\n"
	"forces_include_inertia = yes, plus seeded Gaussian noise and zero offsets.\n"
	"\n"
	"Exit status: 0 ok, 1 a failed computation or write, 2 bad usage or bad input\n"
	"(a bad plan key, an unknown mode, a model lacking a planned condition).\n";

struct opts {
	const char *out;
	int has_seed, has_noise, quiet;
	unsigned long long seed;
	double noise;
	pmm_synth_list depths;
};

static int parse_seed(const char *s, unsigned long long *out)
{
	char *end;
	if (!*s || *s == '-' || *s == '+')
		return -1;
	*out = strtoull(s, &end, 10);
	return *end ? -1 : 0;
}

static int parse_args(int argc, char **argv, struct opts *o)
{
	static const struct option longopts[] = {
		{"output", required_argument, NULL, 'o'}, {"seed", required_argument, NULL, 's'},
		{"noise", required_argument, NULL, 'n'},  {"depth", required_argument, NULL, 'd'},
		{"quiet", no_argument, NULL, 'q'},        {"help", no_argument, NULL, 'h'},
		{NULL, 0, NULL, 0}};
	int ch;
	double v;
	optind = 1;
	while ((ch = getopt_long(argc, argv, "o:s:n:d:qh", longopts, NULL)) != -1) {
		switch (ch) {
		case 'o':
			o->out = optarg;
			break;
		case 's':
			if (parse_seed(optarg, &o->seed))
				return pmm_cli_usage_error("synth", "--seed: expected a whole number >= 0, found '%s'", optarg);
			o->has_seed = 1;
			break;
		case 'n':
			if (pmm_cli_parse_double(optarg, &v) || v < 0)
				return pmm_cli_usage_error("synth", "--noise: expected a factor >= 0, found '%s'", optarg);
			o->noise = v;
			o->has_noise = 1;
			break;
		case 'd':
			if (pmm_cli_parse_double(optarg, &v) || !(v > 1))
				return pmm_cli_usage_error("synth", "--depth: expected h/T > 1, found '%s'", optarg);
			if (o->depths.n == PMM_SYNTH_LIST_MAX)
				return pmm_cli_usage_error("synth", "--depth: at most %d depths", PMM_SYNTH_LIST_MAX);
			o->depths.v[o->depths.n++] = v;
			break;
		case 'q':
			o->quiet = 1;
			break;
		default:
			return pmm_cli_other_option("synth", ch, usage_text);
		}
	}
	if (argc - optind != 2)
		return pmm_cli_usage_error("synth", argc - optind < 2 ? "expected a MODEL and a PLAN file"
								       : "expected only a MODEL and a PLAN file");
	if (!o->out)
		return pmm_cli_usage_error("synth", "missing -o DIR (the campaign folder to write)");
	return 0;
}

static const char *base_name(const char *path)
{
	const char *s = strrchr(path, '/');
	return s ? s + 1 : path;
}

static void apply_overrides(const struct opts *o, pmm_synth_plan *plan)
{
	if (o->has_seed)
		plan->seed = (uint64_t)o->seed;
	if (o->has_noise)
		pmm_synth_plan_scale_noise(plan, o->noise);
	if (o->depths.n) {
		plan->depths = o->depths;
		plan->all_depths = 0;
	}
}

/* The signal that asked the write to stop. A signal handler can only set a
 * flag of static storage; the library asks for it between runs
 * (pmm_synth_write_until), removes its temporary folder and leaves the old
 * campaign, and the signal is raised again at the end so that the caller
 * sees the program end by it (unless it came after the new campaign was in
 * place: then it stopped nothing and the exit status says success). */
static volatile sig_atomic_t stop_signal;

static void on_stop_signal(int sig)
{
	stop_signal = sig;
}

static int stop_requested(void *user)
{
	(void)user;
	return stop_signal != 0;
}

/* Catches the signals that ask a program to stop, except those ignored on
 * entry (a background job's SIGINT stays ignored); restore puts back what
 * was there. */
#define NSTOP 3
static void catch_stop_signals(struct sigaction old[NSTOP], int restore)
{
	static const int sigs[NSTOP] = {SIGINT, SIGTERM, SIGHUP};
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_stop_signal;
	sigemptyset(&sa.sa_mask);
	for (size_t i = 0; i < NSTOP; i++) {
		if (restore)
			sigaction(sigs[i], &old[i], NULL);
		else if (sigaction(sigs[i], NULL, &old[i]) == 0 && old[i].sa_handler != SIG_IGN)
			sigaction(sigs[i], &sa, NULL);
	}
}

int cmd_synth(int argc, char **argv)
{
	struct opts o = {0};
	int st = parse_args(argc, argv, &o);
	if (st != 0)
		return st < 0 ? pmm_cli_flush_stdout() : st;
	const char *model_path = argv[optind], *plan_path = argv[optind + 1];
	pmm_error err = {0};
	pmm_model *model = NULL;
	pmm_synth_plan *plan = NULL;
	st = pmm_model_read(model_path, &model, &err);
	if (st != PMM_OK)
		return pmm_cli_report("synth", st, &err);
	st = pmm_synth_plan_read(plan_path, &plan, &err);
	if (st != PMM_OK) {
		pmm_model_free(model);
		return pmm_cli_report("synth", st, &err);
	}
	apply_overrides(&o, plan);
	pmm_synth_summary sum;
	pmm_error_clear(&err);
	struct sigaction saved[NSTOP];
	catch_stop_signals(saved, 0);
	st = pmm_synth_write_until(model, base_name(model_path), plan, o.out, stop_requested, NULL, &sum,
				   &err);
	/* the handlers stay until the exit: a signal after the swap (the new
	 * campaign is whole) must not end the program with a signal's status */
	int code = PMM_EXIT_OK;
	if (st != PMM_OK) {
		code = pmm_cli_report("synth", st, &err);
		if (st == PMM_EIO)  /* inputs were read: this is a failed write */
			code = PMM_EXIT_FAIL;
	} else if (!o.quiet)
		fprintf(stderr, "pmm synth: %zu runs of %zu condition(s), %zu samples, %.3g MB of logs in %s\n",
		       sum.nruns, sum.nconditions, sum.nsamples, sum.nbytes / 1e6, o.out);
	pmm_synth_plan_free(plan);
	pmm_model_free(model);
	int wr = pmm_cli_flush_stdout();
	if (stop_signal && st != PMM_OK) {  /* a signal after the swap stopped nothing */
		catch_stop_signals(saved, 1);
		raise(stop_signal);
	}
	return code ? code : wr;
}
