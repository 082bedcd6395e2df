/* ms_rng.h - the project's random numbers: xoshiro256** seeded by SplitMix64.
 *
 * Why these: xoshiro256** (Blackman & Vigna, 2018) is small (32 bytes of
 * state, plain data that a checkpoint can store and restore exactly), fast,
 * and passes BigCrush; SplitMix64 (Steele, Lea & Flood, 2014) is the
 * recommended way to expand one 64-bit seed into its state and doubles as a
 * cheap counter-based hash for deriving independent streams.
 *
 * Determinism: every draw depends only on the state, never on a global (no
 * rand()), so one generator per run, consumed by one thread, gives the same
 * sequence on every machine.  Work done in parallel (the evaluations of a
 * generation) gets its own stream from ms_rng_derive(seed, generation,
 * index), so the order in which threads run cannot change any number.
 */
#ifndef MS_RNG_H
#define MS_RNG_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint64_t s[4];          /* xoshiro256** state; never all zero */
    bool have_spare;        /* a cached second normal deviate (polar method) */
    double spare;
} ms_rng;

/* One SplitMix64 step: advances *x and returns the next output. */
uint64_t ms_splitmix64(uint64_t *x);

/* Seed the generator from one 64-bit value (any value, 0 included). */
void ms_rng_seed(ms_rng *r, uint64_t seed);

/* Seed of the independent stream for work item (generation, index) of a run
 * with the given seed: a SplitMix64 hash of the three; bijective in each. */
uint64_t ms_rng_derive(uint64_t seed, uint64_t generation, uint64_t index);

/* Next raw 64-bit output. */
uint64_t ms_rng_next(ms_rng *r);

/* Uniform double in [0, 1) with 53 random bits. */
double ms_rng_uniform(ms_rng *r);

/* Uniform integer in [0, n) without modulo bias; n > 0 (n == 0 returns 0). */
uint64_t ms_rng_below(ms_rng *r, uint64_t n);

/* Standard normal deviate (Marsaglia polar method; pairs cached in the state). */
double ms_rng_normal(ms_rng *r);

#endif
