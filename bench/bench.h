/* What the benchmark programs share: their clocks and the one way a
 * benchmark gives up on its input. Static inline functions, as
 * tests/check.h, so each program includes what it uses; the figures and their
 * format stay in each program (scripts/bench-compare.sh and docs read them). */
#ifndef PMM_BENCH_H
#define PMM_BENCH_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static inline double bench_seconds(clockid_t id)
{
	struct timespec ts;
	clock_gettime(id, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Wall-clock time (CLOCK_MONOTONIC), s. */
static inline double bench_wall(void)
{
	return bench_seconds(CLOCK_MONOTONIC);
}

/* CPU time of this process, s: the figure on a machine shared with others. */
static inline double bench_cpu(void)
{
	return bench_seconds(CLOCK_PROCESS_CPUTIME_ID);
}

/* Wall-clock time, or the process's CPU time when PMM_BENCH_CLOCK=cpu
 * (scripts/bench-compare.sh: the work done rather than the time waited for a
 * core), s. */
static inline double bench_clock(void)
{
	const char *c = getenv("PMM_BENCH_CLOCK");
	return c && strcmp(c, "cpu") == 0 ? bench_cpu() : bench_wall();
}

/* Says "prog: what: text" on stderr and returns 1, the exit status of a
 * benchmark whose input could not be read or prepared. */
static inline int bench_fail(const char *prog, const char *what, const char *text)
{
	fprintf(stderr, "%s: %s: %s\n", prog, what, text);
	return 1;
}

#endif
