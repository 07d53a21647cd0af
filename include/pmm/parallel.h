/* pmm/parallel.h: how many threads the threaded stages (the analysis of a
 * campaign's runs, the Monte Carlo draws) use. Every threaded stage gives
 * the same result, bit for bit, whatever the number of threads: each work
 * item writes only its own slot and items do not share state. */
#ifndef PMM_PARALLEL_H
#define PMM_PARALLEL_H

#define PMM_MAX_THREADS 64

/* The online cores of this machine, 1..PMM_MAX_THREADS: the default of the
 * CLI's --threads. */
int pmm_parallel_cores(void);

#endif
