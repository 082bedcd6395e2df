/* ms_ckpt.h - GA checkpoint files: the complete state after a generation.
 *
 * A versioned plain-text file ("multisteer-ga-checkpoint 1" first line), one
 * "key value..." record per line: the settings, the caller's own settings
 * (free key/value pairs, e.g. the fitness biases), the generator state, the
 * counters, the per-generation statistics and the ranked population.  Every
 * double is written as a C99 hex float (%a), so reading restores it bit for
 * bit and a resumed run continues exactly as the uninterrupted one would.
 * Written to a temporary file, fsync'ed, then renamed: a kill at any moment
 * leaves either the previous or the new checkpoint, never half of one.
 *
 * Resume in two phases: ms_ckpt_read_header() gives the settings so the caller
 * can rebuild the problem and size the memory, ms_ga_init() with them, then
 * ms_ckpt_read_state() fills the population and counters.
 */
#ifndef MS_CKPT_H
#define MS_CKPT_H

#include <stddef.h>
#include <stdint.h>

#include "ms_ga.h"

#define MS_CKPT_VERSION 1
#define MS_CKPT_MAX_EXTRA 32u

typedef struct {
    char key[32];               /* no spaces */
    char value[128];            /* no newline */
} ms_ckpt_kv;

typedef struct {
    char problem[32];           /* the caller's problem name */
    uint32_t n_genes;
    ms_ga_settings set;
    uint32_t generation;
    ms_ckpt_kv extra[MS_CKPT_MAX_EXTRA];
    uint32_t n_extra;
} ms_ckpt_header;

/* Write the state of a started run to path (temp + fsync + rename); 0 on success,
 * -1 with errno set on an I/O error.  extra: caller settings (n_extra <= MS_CKPT_MAX_EXTRA). */
int ms_ckpt_write(const char *path, const ms_ga *ga, const char *problem,
                  const ms_ckpt_kv *extra, uint32_t n_extra);

/* Read the settings part; 0 on success, else -1 and a message (line, field) in err. */
int ms_ckpt_read_header(const char *path, ms_ckpt_header *h, char *err, size_t err_len);

/* Restore the state into ga (initialised with the header's settings and a problem with the
 * header's n_genes); 0 on success, else -1 and a message in err. */
int ms_ckpt_read_state(const char *path, ms_ga *ga, char *err, size_t err_len);

/* Value of key in the header's extra pairs, or NULL. */
const char *ms_ckpt_extra(const ms_ckpt_header *h, const char *key);

#endif
