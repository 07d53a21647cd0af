/* Shared helpers of the libFuzzer harnesses in fuzz/: every libpmm parser
 * reads a named file, so each input is written to a file in a private
 * scratch folder (in /dev/shm when it exists, for speed) and the parser is
 * given that path. The folder is made once per process and removed at exit.
 *
 * FUZZ_ASSERT turns a broken promise of the library (a finite value that is
 * not finite, an error without a text, a round trip that changes a model)
 * into a crash, so that the fuzzer keeps the input as it keeps a real one:
 * "never silently corrupt a result" is checked, not only "never crash". */
#ifndef PMM_FUZZ_COMMON_H
#define PMM_FUZZ_COMMON_H

#include <pmm/error.h>

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#define FUZZ_ASSERT(cond, ...)                                                  \
	do {                                                                    \
		if (!(cond)) {                                                  \
			fprintf(stderr, "%s:%d: broken promise: %s: ", __FILE__, \
				__LINE__, #cond);                               \
			fprintf(stderr, __VA_ARGS__);                           \
			fputc('\n', stderr);                                    \
			abort();                                                \
		}                                                               \
	} while (0)

/* The scratch folder of this process (created on the first call). */
const char *fuzz_dir(void);

/* Writes data[0..size) to fuzz_dir()/name and returns the full path (a
 * static buffer per name slot: slot 0..3). Aborts if the write fails: a
 * harness that cannot write its input would test nothing. */
const char *fuzz_file(int slot, const char *name, const uint8_t *data, size_t size);

/* Checks what every failed read must give: a negative known code, a
 * NUL-terminated non-empty text, non-negative line and column. */
void fuzz_check_error(int status, const pmm_error *err);

/* The outcome of a read that gives an object through out: 1 when status is
 * PMM_OK; otherwise checks the error (fuzz_check_error) and that nothing was
 * given (out NULL), and returns 0. */
int fuzz_read_ok(int status, const pmm_error *err, const void *out);

#endif
