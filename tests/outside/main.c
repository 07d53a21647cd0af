/* A program outside pmm's tree that uses the installed libpmm (built by
 * tests/install.sh through pkg-config and through find_package): the
 * straight line y = 1 + 2 x recovered exactly by least squares with an
 * intercept, and a number written the way pmm writes data. */
#include <pmm/pmm.h>

#include <math.h>
#include <stdio.h>

int main(void)
{
	const double X[] = {1, 0, 1, 1, 1, 2, 1, 3, 1, 4};
	double y[5];
	for (int i = 0; i < 5; i++)
		y[i] = 1 + 2 * X[2 * i + 1];
	const char *names[] = {"0", "x"};
	pmm_regress_input in = {.n = 5, .p = 2, .X = X, .y = y, .names = names, .has_intercept = 1,
				.intercept_col = 0};
	pmm_regress_result *r = NULL;
	pmm_error err = {0};
	if (pmm_regress_dense(&in, &r, &err) != PMM_OK) {
		fprintf(stderr, "outside: %s\n", err.text);
		return 1;
	}
	char b0[PMM_REAL_TEXT_MAX], b1[PMM_REAL_TEXT_MAX];
	printf("pmm %s: intercept %s slope %s\n", pmm_version(), pmm_number_text(b0, sizeof b0, r->coef[0].value),
	       pmm_number_text(b1, sizeof b1, r->coef[1].value));
	const int good = fabs(r->coef[0].value - 1) < 1e-12 && fabs(r->coef[1].value - 2) < 1e-12;
	pmm_regress_result_free(r);
	return good ? 0 : 1;
}
