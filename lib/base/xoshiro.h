/* Private: the pseudo-random core shared by pmm synth's sensor noise and the
 * Monte Carlo draws: splitmix64 (Steele, Lea, Flood 2014) to spread a seed
 * into state, and xoshiro256** (Blackman, Vigna 2018). Deterministic and
 * independent of libc, so the same seed gives the same files everywhere. */
#ifndef PMM_XOSHIRO_H
#define PMM_XOSHIRO_H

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

#endif
