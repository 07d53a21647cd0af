/* Private: the pseudo-random core shared by pmm synth's sensor noise and the
 * Monte Carlo draws: splitmix64 (Steele, Lea, Flood 2014) to spread a seed
 * into state, and xoshiro256** (Blackman, Vigna 2018). Deterministic and
 * independent of libc, so the same seed gives the same files everywhere. */
#ifndef PMM_XOSHIRO_H
#define PMM_XOSHIRO_H

#include <math.h>
#include <stdint.h>

static inline uint64_t pmm_splitmix64(uint64_t *x)
{
	uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
	return z ^ (z >> 31);
}

static inline uint64_t pmm_rotl64(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

/* The next output of xoshiro256** with state s[4]. */
static inline uint64_t pmm_xoshiro_next(uint64_t s[4])
{
	uint64_t out = pmm_rotl64(s[1] * 5, 7) * 9, t = s[1] << 17;
	s[2] ^= s[0];
	s[3] ^= s[1];
	s[1] ^= s[2];
	s[0] ^= s[3];
	s[2] ^= t;
	s[3] = pmm_rotl64(s[3], 45);
	return out;
}

/* A standard normal deviate by Marsaglia's polar method (log and sqrt only,
 * no sin/cos) from state s, sym mapping an output of xoshiro256** into
 * (-1, 1) (each stream keeps its own mapping). The deviates come in pairs:
 * the second waits in *spare while *have_spare. */
static inline double pmm_xoshiro_polar(uint64_t s[4], double (*sym)(uint64_t), int *have_spare,
				       double *spare)
{
	if (*have_spare) {
		*have_spare = 0;
		return *spare;
	}
	double u, v, q;
	do {
		u = sym(pmm_xoshiro_next(s));
		v = sym(pmm_xoshiro_next(s));
		q = u * u + v * v;
	} while (q >= 1.0 || q == 0.0);
	double f = sqrt(-2.0 * log(q) / q);
	*spare = v * f;
	*have_spare = 1;
	return u * f;
}

#endif
