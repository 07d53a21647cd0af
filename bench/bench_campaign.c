/* Benchmark: the whole campaign, harmonics through Tables 3-5 (pmm fit --all
 * in the library), in seconds and with peak memory, for the shipped simulated
 * Esso Osaka campaign and for a generated large one (at least 1 GB of time
 * series: the shipped plan sampled at a higher rate). The runs are analysed
 * on the online cores, as `pmm fit --all` does by default, and, for the
 * large campaign, also on one thread. Each fit runs in a forked child so
 * that its peak RSS is its own (wait4's ru_maxrss).
 * Usage: bench_campaign [GB (default 1.0; 0 skips the large campaign)] [dir] */
#include <pmm/campaign.h>
#include <pmm/campaignfit.h>
#include <pmm/parallel.h>
#include <pmm/report.h>
#include <pmm/synth.h>

#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench.h"

/* The whole chain in this process: read, analyse every run, fit, tables. */
static int whole_campaign(const char *path, int nthreads)
{
	pmm_error e = {0};
	pmm_campaign *c = NULL;
	if (pmm_campaign_read(path, &c, &e) != PMM_OK) {
		fprintf(stderr, "%s\n", e.text);
		return 1;
	}
	pmm_campaign_fit_opts o;
	pmm_campaign_fit_default(&o);
	o.nthreads = nthreads;
	pmm_campaign_fit *f = NULL;
	if (pmm_campaign_fit_run(c, &o, &f, &e) != PMM_OK) {
		fprintf(stderr, "fit: %s\n", e.text);
		return 1;
	}
	FILE *null = fopen("/dev/null", "w");
	pmm_report_opts ro;
	pmm_report_default(&ro);
	for (int eq = 0; eq < 3; eq++)
		pmm_report_coefficients(null, f->model, eq, PMM_TABLE_T, &ro);
	fclose(null);
	pmm_campaign_fit_free(f);
	pmm_campaign_free(c);
	return 0;
}

/* The size of a campaign's logs, MB. */
static double logs_mb(const char *path)
{
	pmm_error e = {0};
	pmm_campaign *c = NULL;
	if (pmm_campaign_read(path, &c, &e) != PMM_OK)
		return NAN;
	double bytes = 0;
	for (size_t i = 0; i < c->nrun; i++) {
		struct stat st;
		if (stat(c->run[i].file, &st) == 0)
			bytes += (double)st.st_size;
	}
	pmm_campaign_free(c);
	return bytes / 1e6;
}

static int measure(const char *label, const char *path, double mb, int nthreads)
{
	double t0 = bench_wall();
	pid_t pid = fork();
	if (pid == 0) {
		/* the allocator settings of the pmm program (tools/pmm.c) */
		mallopt(M_MMAP_THRESHOLD, 256 << 20);
		mallopt(M_TRIM_THRESHOLD, 512 << 20);
		_exit(whole_campaign(path, nthreads));
	}
	int status;
	struct rusage ru;
	if (pid < 0 || wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status)) {
		fprintf(stderr, "%s: the fit failed\n", label);
		return 1;
	}
	double dt = bench_wall() - t0;
	printf("%s, %d thread%s: %.1f MB of logs, harmonics through Tables 3-5 in %.2f s (%.0f MB/s), "
	       "peak RSS %.0f MiB\n", label, nthreads, nthreads > 1 ? "s" : "", mb, dt, mb / dt,
	       ru.ru_maxrss / 1024.0);
	return 0;
}

int main(int argc, char **argv)
{
	double gb = argc > 1 ? atof(argv[1]) : 1.0;
	const char *dir = argc > 2 ? argv[2] : "/tmp";
	pmm_error e = {0};
	int cores = pmm_parallel_cores();
	const char *shipped = "testdata/esso-osaka/campaign/campaign.ini";
	if (measure("shipped campaign", shipped, logs_mb(shipped), cores))
		return 1;
	if (!(gb > 0))
		return 0;
	pmm_model *m = NULL;
	pmm_synth_plan *p = NULL;
	if (pmm_model_read("testdata/esso-osaka/models/esso-osaka-exchanged.csv", &m, &e) != PMM_OK ||
	    pmm_synth_plan_read("testdata/esso-osaka/plan.ini", &p, &e) != PMM_OK) {
		fprintf(stderr, "%s (run from the source root)\n", e.text);
		return 1;
	}
	/* the shipped plan writes 4.97 MB at 10 Hz; scale the rate to the size
	 * asked, with a margin (the logs do not grow exactly with the rate) */
	p->rate *= ceil(1.05 * gb * 1000.0 / 4.97);
	char out[512];
	snprintf(out, sizeof out, "%s/pmm_bench_campaign", dir);
	pmm_synth_summary sum;
	double t0 = bench_wall();
	if (pmm_synth_write(m, "esso-osaka-exchanged.csv", p, out, &sum, &e) != PMM_OK) {
		fprintf(stderr, "synth: %s\n", e.text);
		return 1;
	}
	printf("large campaign: %zu runs, %zu samples (%.0f Hz), %.2f GB generated in %.1f s\n", sum.nruns,
	       sum.nsamples, p->rate, sum.nbytes / 1e9, bench_wall() - t0);
	char path[600];
	snprintf(path, sizeof path, "%s/campaign.ini", out);
	/* twice: the first pass may read part of the logs from disk (a page cache
	 * smaller than the campaign); the second is the in-memory figure that the
	 * ingest benchmark's is comparable to */
	int rc = measure("large campaign, first pass", path, sum.nbytes / 1e6, cores);
	if (rc == 0)
		rc = measure("large campaign, second pass", path, sum.nbytes / 1e6, cores);
	if (rc == 0 && cores > 1)
		rc = measure("large campaign, for comparison", path, sum.nbytes / 1e6, 1);
	char cmd[700];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
	if (system(cmd) != 0)
		fprintf(stderr, "could not remove %s\n", out);
	pmm_synth_plan_free(p);
	pmm_model_free(m);
	return rc;
}
