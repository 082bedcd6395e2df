/* ms_rng.c - xoshiro256** / SplitMix64 (public-domain algorithms, our code). */
#include "ms_rng.h"

#include <math.h>

uint64_t ms_splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void ms_rng_seed(ms_rng *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++)
        r->s[i] = ms_splitmix64(&x);
    /* SplitMix64 is a bijection of its counter, so four consecutive outputs
     * cannot all be zero; keep the guard anyway for a restored state. */
    if ((r->s[0] | r->s[1] | r->s[2] | r->s[3]) == 0)
        r->s[0] = 1;
    r->have_spare = false;
    r->spare = 0.0;
}

uint64_t ms_rng_derive(uint64_t seed, uint64_t generation, uint64_t index)
{
    /* Chain the three through the mixer so that neighbouring (generation,
     * index) pairs give unrelated seeds. */
    uint64_t x = seed;
    uint64_t h = ms_splitmix64(&x);
    x = h ^ generation;
    h = ms_splitmix64(&x);
    x = h ^ index;
    return ms_splitmix64(&x);
}

static inline uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t ms_rng_next(ms_rng *r)
{
    uint64_t *s = r->s;
    const uint64_t result = rotl(s[1] * 5u, 7) * 9u;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double ms_rng_uniform(ms_rng *r)
{
    return (double)(ms_rng_next(r) >> 11) * 0x1.0p-53;
}

uint64_t ms_rng_below(ms_rng *r, uint64_t n)
{
    if (n == 0)
        return 0;
    /* Rejection of the top partial block: unbiased, and in expectation
     * fewer than two draws for any n. */
    const uint64_t limit = UINT64_MAX - (UINT64_MAX % n);
    uint64_t v;
    do {
        v = ms_rng_next(r);
    } while (v >= limit);
    return v % n;
}

double ms_rng_normal(ms_rng *r)
{
    if (r->have_spare) {
        r->have_spare = false;
        return r->spare;
    }
    double u, v, s;
    do {
        u = 2.0 * ms_rng_uniform(r) - 1.0;
        v = 2.0 * ms_rng_uniform(r) - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = sqrt(-2.0 * log(s) / s);
    r->spare = v * m;
    r->have_spare = true;
    return u * m;
}
