/* ms_shard.h - one share of a study's independent candidates (steeropt --shard I/N, merge).
 *
 * A study whose candidates are independent (the lane-change checks of the front's points, the
 * biases of the sweep) can run as N processes with no link between them: shard I (1..N)
 * evaluates the candidates k (0-based) with k mod N = I - 1, writes them to its directory, and
 * `steeropt merge` joins the N directories into what one run writes, byte for byte.  A batch
 * engine (a Slurm job array, GNU parallel) needs no change to run it.  The candidates' results
 * never depend on the shard that computed them: every one is seeded by its own index.
 */
#ifndef MS_SHARD_H
#define MS_SHARD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define MS_SHARD_MAX 4096u

typedef struct {
    uint32_t index;   /* 1..count */
    uint32_t count;   /* 1..MS_SHARD_MAX; 1 = the whole study */
} ms_shard;

/* "I/N" (decimal, 1 <= I <= N <= MS_SHARD_MAX, nothing else) into *s; 0, or -1. */
int ms_shard_parse(const char *text, ms_shard *s);

/* Whether shard s evaluates candidate k (0-based). */
static inline bool ms_shard_owns(const ms_shard *s, uint32_t k) { return k % s->count == s->index - 1u; }

/* FNV-1a 64 of the bytes of a file (binds a shard's results to the exact state they were made for);
 * 0, or -1 with "path: why" in err. */
int ms_file_fnv1a64(const char *path, uint64_t *hash, char *err, size_t errlen);

#endif
