/* A main for the fuzz harnesses without libFuzzer: feeds each file named on
 * the command line to LLVMFuzzerTestOneInput once, so that a compiler
 * without the fuzzer runtime (gcc, or clang without libclang-rt) can replay
 * the kept inputs of testdata/fuzz/ (tests/regress_inputs.sh). A broken
 * check aborts, as under the fuzzer; a clean replay exits 0. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
	for (int i = 1; i < argc; i++) {
		FILE *f = fopen(argv[i], "rb");
		if (!f) {
			perror(argv[i]);
			return 2;
		}
		size_t cap = 1 << 16, n = 0, got;
		uint8_t *buf = malloc(cap);
		while (buf && (got = fread(buf + n, 1, cap - n, f)) > 0) {
			n += got;
			if (n == cap) {
				uint8_t *b = realloc(buf, cap *= 2);
				if (!b) {
					free(buf);
					buf = NULL;
				} else {
					buf = b;
				}
			}
		}
		fclose(f);
		if (!buf) {
			fprintf(stderr, "%s: out of memory\n", argv[i]);
			return 2;
		}
		LLVMFuzzerTestOneInput(buf, n);
		free(buf);
	}
	return 0;
}
