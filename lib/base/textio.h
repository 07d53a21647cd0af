/* Private: the one way pmm's readers open and read text files from outside,
 * so that a folder, a device, a FIFO without a writer, an endless line, a NUL
 * byte or a path with control characters ends in a clear error instead of a
 * hang, unbounded memory or silently truncated text (docs/robustness.md,
 * "Bounded reading").
 *
 * The limits have defaults and are set by environment variables, read at
 * each open (the library keeps no state):
 *   PMM_LINE_MAX    longest line in bytes (default 4 MiB)
 *   PMM_HEADER_MAX  most bytes before a log's first data row, and the
 *                   largest settings file: campaign, plan, runs list, model,
 *                   trials (default 16 MiB)
 *   PMM_FIFO_WAIT   seconds to wait for a FIFO's writer (default 10) */
#ifndef PMM_TEXTIO_H
#define PMM_TEXTIO_H

#include <pmm/error.h>
#include <stddef.h>
#include <stdio.h>
#include <sys/types.h>

#pragma GCC visibility push(hidden)

#define PMM_LINE_MAX_DEFAULT ((size_t)4 << 20)
#define PMM_HEADER_MAX_DEFAULT ((size_t)16 << 20)
#define PMM_FIFO_WAIT_DEFAULT 10.0

typedef struct pmm_text_limits {
	size_t line_max;    /* bytes per line, '\n' excluded */
	size_t header_max;  /* bytes before the first data row / of a settings file */
	double fifo_wait;   /* seconds */
} pmm_text_limits;

/* The limits: defaults, overridden by the environment. A variable that is
 * not a whole number >= 1 (seconds > 0 for PMM_FIFO_WAIT) is an error. */
int pmm_text_limits_get(pmm_text_limits *lim, pmm_error *err);

/* A path is usable when it is not empty and holds no control character
 * (bytes 1-31 and 127); what names the path in the message ("the log of run
 * R1"). Returns PMM_OK or PMM_EPARSE. */
int pmm_text_path_check(const char *path, const char *what, pmm_error *err);

/* Opens path for reading: a regular file, or a FIFO whose writer appears
 * within lim->fifo_wait seconds. A folder, a device or a socket is refused
 * (PMM_EIO, "is a folder, not a file"; hint, when not NULL, is added to the
 * folder message, e.g. "give DIR/campaign.ini"). lim may be NULL (read from
 * the environment). */
int pmm_text_open(const char *path, const pmm_text_limits *lim, const char *hint, FILE **fp,
		  pmm_error *err);

/* The bound check any read path calls with the length of a line (or of a
 * line still growing): PMM_OK, or PMM_EPARSE naming the file, the line and
 * the limit. */
int pmm_text_line_check(const pmm_text_limits *lim, const char *path, long line, size_t len,
			pmm_error *err);

/* The same for the bytes read so far before the first data row (or of a
 * whole settings file). */
int pmm_text_header_check(const pmm_text_limits *lim, const char *path, long line, size_t bytes,
			  pmm_error *err);

/* A bounded getline: reads one line (with its '\n') into *buf (grown as
 * needed, caller frees), counts *total bytes against lim->header_max, and
 * refuses a line longer than lim->line_max or holding a NUL byte. Returns the
 * length (> 0), 0 at the end of the file, or a negative status with err set
 * (line is the number of the line being read). */
ssize_t pmm_text_getline(char **buf, size_t *cap, FILE *fp, const pmm_text_limits *lim,
			 const char *path, long line, size_t *total, pmm_error *err);

#pragma GCC visibility pop

#endif
