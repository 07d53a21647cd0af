/* Random streams for the Monte Carlo: a draw's stream is a pure function of
 * (seed, draw index), so results do not depend on which thread made the
 * draw. splitmix64 (Steele, Lea, Flood 2014) spreads (seed, stream) into
 * the 256-bit state of xoshiro256** (Blackman, Vigna 2018); normal deviates
 * by Marsaglia's polar method. */
#include "xoshiro.h"

#include <pmm/mc.h>

#include <math.h>

void pmm_mc_rng_init(pmm_mc_rng *r, uint64_t seed, uint64_t stream)
{
	uint64_t a = seed, b = stream ^ 0x6A09E667F3BCC909ull;
	uint64_t x = pmm_splitmix64(&a) ^ pmm_splitmix64(&b);
	for (int i = 0; i < 4; i++)
		r->s[i] = pmm_splitmix64(&x);
	r->have_spare = 0;
	r->spare = 0.0;
}

uint64_t pmm_mc_rng_next(pmm_mc_rng *r)
{
	return pmm_xoshiro_next(r->s);
}

double pmm_mc_rng_uniform(pmm_mc_rng *r)
{
	return (double)(pmm_mc_rng_next(r) >> 11) * 0x1.0p-53;
}

uint64_t pmm_mc_rng_below(pmm_mc_rng *r, uint64_t n)
{
	/* rejection of the incomplete last block of 2^64 */
	uint64_t lim = UINT64_MAX - UINT64_MAX % n;
	uint64_t x;
	do
		x = pmm_mc_rng_next(r);
	while (x >= lim);
	return x % n;
}

/* An output as 2 U - 1, U = pmm_mc_rng_uniform's mapping of it. */
static double symmetric(uint64_t x)
{
	return 2.0 * ((double)(x >> 11) * 0x1.0p-53) - 1.0;
}

double pmm_mc_rng_normal(pmm_mc_rng *r)
{
	return pmm_xoshiro_polar(r->s, symmetric, &r->have_spare, &r->spare);
}
