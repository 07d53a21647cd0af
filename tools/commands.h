/* The pmm program's commands and the helpers they share (tools/cli.c). */
#ifndef PMM_TOOLS_COMMANDS_H
#define PMM_TOOLS_COMMANDS_H

#include <pmm/error.h>
#include <pmm/report.h>
#include <stdio.h>

struct pmm_command {
	const char *name;
	const char *summary;
	int (*run)(int argc, char **argv); /* argv[0] is the command name */
};

int cmd_harmonics(int argc, char **argv);
int cmd_table(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_synth(int argc, char **argv);
int cmd_sim(int argc, char **argv);
int cmd_verify(int argc, char **argv);
int cmd_replay(int argc, char **argv);
int cmd_identify(int argc, char **argv);
int cmd_mc(int argc, char **argv);
int cmd_remedies(int argc, char **argv);
int cmd_sensitivity(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_check(int argc, char **argv);
int cmd_uncertainty(int argc, char **argv);

/* Output formats: the library's one type, pmm_report_format (pmm/report.h).
 * A command offers a set of them, a mask of PMM_CLI_FORMAT(f) bits. */
#define PMM_CLI_FORMAT(f) (1u << (unsigned)(f))
/* csv, text and markdown: the set of the commands that write tables */
#define PMM_CLI_FORMATS_TABLE \
	(PMM_CLI_FORMAT(PMM_REPORT_CSV) | PMM_CLI_FORMAT(PMM_REPORT_TEXT) | PMM_CLI_FORMAT(PMM_REPORT_MARKDOWN))
#define PMM_CLI_FORMATS_ALL (PMM_CLI_FORMATS_TABLE | PMM_CLI_FORMAT(PMM_REPORT_LATEX))

/* Parses a format name (pmm_report_format_parse) into *fmt and returns 0 when
 * it is one of the set `offered`; otherwise prints the usage error of command
 * cmd, naming the offered formats, and returns 2. */
int pmm_cli_parse_format(const char *cmd, const char *s, unsigned offered, pmm_report_format *fmt);
/* --procedure sequential|joint into *procedure (PMM_FIT_*); a usage error otherwise. */
int pmm_cli_parse_procedure(const char *cmd, const char *s, int *procedure);

/* "OPT: 'ARG' is not a number" unless arg is a finite number, into *v:
 * returns 0, or 2 after the usage error of command cmd. */
int pmm_cli_number(const char *cmd, const char *opt, const char *arg, double *v);

/* The end of every command's option switch: -h/--help prints usage on
 * stdout and returns -1 (the command flushes and exits 0); any other ch
 * (getopt's '?' too) is the usage error "bad option" of command cmd (2). */
int pmm_cli_other_option(const char *cmd, int ch, const char *usage);

/* The index of s among a command's choices names[0..n) (its own option
 * values, such as replay --output), or -1. */
int pmm_cli_choice(const char *s, const char *const *names, int n);

/* The operands after the options: exactly one (second NULL) or two, into
 * *first and *second; returns 0, or 2 after the usage error "expected
 * WHAT" of command cmd. */
int pmm_cli_operands(const char *cmd, int argc, char **argv, const char *what, const char **first,
		     const char **second);

/* Reads the model file path (pmm_model_read) into *m: returns 0, or the
 * exit code after the error report of command cmd. */
struct pmm_model;
int pmm_cli_model_read(const char *cmd, const char *path, struct pmm_model **m);
/* The condition a command sails on model m: the first ahead condition at
 * h/T h_T (to 1e-9), or the first ahead condition when h_T is NaN. Returns
 * 0 with its index in *cond, or -1 when the model has none. */
int pmm_cli_ahead_condition(const struct pmm_model *m, double h_T, size_t *cond);

/* The simulator options shared by the commands that sail a model (sim,
 * verify, replay, mc), as getopt codes for their option tables: -t/--rtol
 * and the long options below, each into its field of pmm_sim_config. */
enum {
	PMM_CLI_SIM_RTOL = 't',         /* -t, --rtol TOL */
	PMM_CLI_SIM_RUDDER_RATE = 0x300, /* --rudder-rate R, deg/s full scale */
	PMM_CLI_SIM_RUDDER_MAX,         /* --rudder-max D, deg */
	PMM_CLI_SIM_ENGINE_TIME,        /* --engine-time T, s full scale */
	PMM_CLI_SIM_PAPER,              /* --paper-rigid-body */
	PMM_CLI_SIM_STEPPER,            /* --stepper rk8pd|rkf45|rkck */
	PMM_CLI_SIM_MODEL_SCALE         /* --model-scale */
};
/* The options every command that sails a model shares, its default case:
 * -f/--format FMT (csv, text or markdown) into *fmt, -h/--help (prints
 * usage, returns -1) and the simulator options above into cfg. Returns 0,
 * -1 after the help, or 2 after a usage error of command cmd; any other ch
 * is pmm_cli_other_option's. */
struct pmm_sim_config;
int pmm_cli_sail_option(const char *cmd, int ch, const char *arg, const char *usage, pmm_report_format *fmt,
			struct pmm_sim_config *cfg);

/* Parses --threads N (1..PMM_MAX_THREADS) into *n and returns 0; otherwise
 * prints the usage error of command cmd and returns 2. */
int pmm_cli_parse_threads(const char *cmd, const char *s, int *n);

/* Exit codes of the program. */
enum { PMM_EXIT_OK = 0, PMM_EXIT_FAIL = 1, PMM_EXIT_USAGE = 2 };

/* Flushes stdout and turns a failed write (disk full, closed pipe) into an
 * error message and exit code 1. Returns the exit code to use. */
int pmm_cli_flush_stdout(void);

/* Prints "pmm CMD: file:line:col: text" to stderr and returns the exit code
 * for the status: 2 for bad input or usage, 1 for a failed computation. */
int pmm_cli_report(const char *cmd, int status, const pmm_error *err);

/* Prints "pmm CMD: message\nTry 'pmm CMD --help'." and returns 2. */
int pmm_cli_usage_error(const char *cmd, const char *fmt, ...)
	__attribute__((format(printf, 2, 3)));

/* Strict number parsing for options: the whole string must be a finite
 * number. Returns 0 on success, -1 otherwise. */
int pmm_cli_parse_double(const char *s, double *out);
int pmm_cli_parse_int(const char *s, long lo, long hi, long *out);

/* The tested range of a simulation result (pmm/sim.h): one line on stderr
 * per quantity that left it, "pmm CMD: WHAT: eta left the tested range ...",
 * and nothing when the run stayed inside or the model records no range
 * (pmm_cli_range_note says that once). */
struct pmm_sim_result;
struct pmm_sim_ship_info;
void pmm_cli_range_warnings(const char *cmd, const char *what, const struct pmm_sim_result *r);
/* One line for a report header: the condition's tested range, or that the
 * model file records none and the range cannot be checked. */
void pmm_cli_range_note(FILE *fp, const char *lead, const struct pmm_sim_ship_info *in);
/* The cell that marks a measure: "inside", "OUTSIDE" (taken after the run
 * left the tested range) or "not checked". */
const char *pmm_cli_range_mark(const struct pmm_sim_result *r, int outside);

/* Writes model m to path under the name path.tmp and renames it into place
 * when complete, so that a failed write leaves no half-written model (pmm
 * fit -o, pmm table -o). Returns PMM_OK, or a status with err filled (the
 * temporary file removed). */
int pmm_cli_model_write(const struct pmm_model *m, const char *path, pmm_error *err);

/* Reads and fits a campaign as `pmm fit --all` does, the
 * runs analysed on nthreads threads; on failure reports it and returns the
 * exit code, else 0. */
struct pmm_campaign;
struct pmm_campaign_fit;
int pmm_cli_fit_campaign(const char *cmd, const char *path, int procedure, int nthreads,
			 struct pmm_campaign **c, struct pmm_campaign_fit **f);
/* Condition k of campaign fit f is one that a command sails (mc, remedies):
 * an ahead condition (an astern block is an overlay, sailed with its ahead
 * condition), and at h/T depth (to 1e-6) when have_depth. */
int pmm_cli_sailed_condition(const struct pmm_campaign_fit *f, size_t k, int have_depth, double depth);

/* How the runs' logs were read (pmm_run_result.note: a header name matched
 * ignoring case, zero readings subtracted...), on stderr, once per distinct
 * note in run order: "pmm CMD: note: run 'ID': NOTE", with "(and K more
 * runs)" after the id when other runs have the same note. res[0..n); runs
 * with an empty note (or not analysed: zeroed) say nothing. Before the
 * notes, each run that the channel checks flagged: "pmm CMD: run 'ID'
 * flagged FLAGS: WHY" (the channel, the time, the values). */
struct pmm_run_result;
void pmm_cli_run_notes(const char *cmd, const struct pmm_run_result *res, size_t n);

/* The campaign fit's notes on stderr: every condition or equation it left
 * out and why ("pmm CMD: condition h/T 1.5 Fn 0.0655: equation Y left out:
 * ..."), so that no command that fits a campaign drops one silently. */
void pmm_cli_fit_notes(const char *cmd, const struct pmm_campaign_fit *f);

#endif
