/* libFuzzer harness of the term parser (lib/term.c): the input, cut at the
 * first NUL and at 256 bytes, is a term string. A term parsed without error
 * must print canonically, parse back to itself, and format in every style
 * and equation within PMM_TERM_TEXT_MAX; a failed parse must give a column
 * inside the string (or one past its end) and leave the constant. */
#include "fuzz_common.h"

#include <pmm/term.h>

#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char s[257];
	size_t n = size < 256 ? size : 256;
	memcpy(s, data, n);
	s[n] = '\0';
	n = strlen(s);
	pmm_term t;
	pmm_error err = {0};
	int st = pmm_term_parse(s, &t, &err);
	if (st != PMM_OK) {
		fuzz_check_error(st, &err);
		FUZZ_ASSERT(st == PMM_EPARSE, "status %d", st);
		FUZZ_ASSERT(err.column >= 1 && (size_t)err.column <= n + 1, "column %ld of %zu",
			    err.column, n);
		pmm_term c = pmm_term_constant();
		FUZZ_ASSERT(pmm_term_equal(&t, &c), "not the constant after an error");
		return 0;
	}
	FUZZ_ASSERT(pmm_term_degree(&t) >= 0 && pmm_term_degree(&t) <= PMM_TERM_MAX_DEGREE,
		    "degree %d", pmm_term_degree(&t));
	char canon[PMM_TERM_TEXT_MAX];
	FUZZ_ASSERT(pmm_term_string(&t, canon, sizeof canon) == PMM_OK, "canonical string");
	pmm_term back;
	FUZZ_ASSERT(pmm_term_parse(canon, &back, &err) == PMM_OK, "'%s' does not parse", canon);
	FUZZ_ASSERT(pmm_term_equal(&t, &back), "'%s' parses to another term", canon);
	for (int style = PMM_TERM_CANON; style <= PMM_TERM_LATEX; style++)
		for (int eq = PMM_EQ_NONE; eq < PMM_EQ_COUNT; eq++) {
			char buf[PMM_TERM_TEXT_MAX];
			FUZZ_ASSERT(pmm_term_format(&t, eq, style, buf, sizeof buf) == PMM_OK,
				    "format style %d eq %d of '%s'", style, eq, canon);
			FUZZ_ASSERT(memchr(buf, '\0', sizeof buf) != NULL, "not terminated");
		}
	(void)pmm_term_parity(&t);
	(void)pmm_term_admissible(&t, PMM_EQ_Y);
	return 0;
}
