/* A minimal test harness: CHECK(cond, ...) records a failure with a message,
 * CHECK_NEAR(a, b, tol) compares with an absolute tolerance, CHECK_REL with a
 * relative one. CHECK_DONE() prints "N passed, N failed" and returns the exit
 * status for main; check_run() is a whole main that runs a table of steps.
 * No global state beyond the two counters of this file. */
#ifndef PMM_TEST_CHECK_H
#define PMM_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_passed_, check_failed_;

#define CHECK(cond, ...)                                                      \
	do {                                                                  \
		if (cond) {                                                   \
			check_passed_++;                                      \
		} else {                                                      \
			check_failed_++;                                      \
			fprintf(stderr, "%s:%d: FAIL: %s: ", __FILE__,        \
				__LINE__, #cond);                             \
			fprintf(stderr, __VA_ARGS__);                         \
			fputc('\n', stderr);                                  \
		}                                                             \
	} while (0)

#define CHECK_NEAR(a, b, tol)                                                 \
	do {                                                                  \
		double ca_ = (a), cb_ = (b), ct_ = (tol);                     \
		CHECK(fabs(ca_ - cb_) <= ct_, "%s = %.17g, %s = %.17g, |diff| %.3g > %.3g", \
		      #a, ca_, #b, cb_, fabs(ca_ - cb_), ct_);                 \
	} while (0)

#define CHECK_REL(a, b, rtol)                                                 \
	do {                                                                  \
		double ca_ = (a), cb_ = (b), ct_ = (rtol);                    \
		double cd_ = fabs(ca_ - cb_) / (fabs(cb_) > 0 ? fabs(cb_) : 1.0); \
		CHECK(cd_ <= ct_, "%s = %.17g, %s = %.17g, rel diff %.3g > %.3g", \
		      #a, ca_, #b, cb_, cd_, ct_);                             \
	} while (0)

#define CHECK_DONE()                                                          \
	(printf("%d passed, %d failed\n", check_passed_, check_failed_),      \
	 check_failed_ ? 1 : 0)

/* One step of a test program: a function that records its own checks. */
typedef void check_step(void);

/* A static table of steps and its length, as check_run() takes them. */
#define CHECK_STEPS(table) (table), sizeof(table) / sizeof *(table)

/* Runs the n steps in order; returns CHECK_DONE(), the exit status for main. */
static inline int check_run(check_step *const *steps, size_t n)
{
	for (size_t i = 0; i < n; i++)
		steps[i]();
	return CHECK_DONE();
}

#endif
