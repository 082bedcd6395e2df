/* ms_nsga2_ckpt.h - NSGA-II checkpoint files: the complete state after a generation.
 *
 * The twin of ms_ckpt.h for ms_nsga2 runs, in its framing (ms_ckpt_verify): a versioned plain-text
 * file ("multisteer-nsga2-checkpoint 2" first line), one "key value..." record per line: the
 * caller's problem name and settings (extra key/value pairs), the settings NSGA-II uses, the
 * generator state, the counters, the per-generation statistics and the population in survival
 * order with its rank and crowding distance; last "end <checksum>", the FNV-1a 64-bit hash of
 * every byte before it.  Every double is a C99 hex float (%a; "inf" for an infinite crowding
 * distance or an infeasible objective), so a resumed run continues bit for bit as the
 * uninterrupted one.  Written to a temporary file, fsync'ed and renamed (ms_atomic_file.h).
 *
 * The reader believes nothing it has not checked: the file under ms_textfile's input policy (at
 * most MS_CKPT_MAX_BYTES), the version and the checksum before any record is read (a cut, flipped
 * or edited byte is refused), then every record known and at most once (the population and
 * statistics in order, each exactly once), every value in its range (settings as ms_nsga2_check
 * allows them, genes inside the problem's bounds and on its grid, objectives hex floats or inf,
 * violations >= 0, ranks below 2P, crowding distances >= 0), the population in survival
 * order and the counters equal to what the settings and the generation give.  Resume in two
 * phases: ms_nsga2_ckpt_read_header (settings, to rebuild the problem and size the memory), then
 * ms_nsga2_init with them and ms_nsga2_ckpt_read_state.
 */
#ifndef MS_NSGA2_CKPT_H
#define MS_NSGA2_CKPT_H

#include <stddef.h>
#include <stdint.h>

#include "ms_ckpt.h"
#include "ms_nsga2.h"

#define MS_NSGA2_CKPT_VERSION 2

typedef struct {
    ms_ckpt_header ga;           /* problem, n_genes, the settings NSGA-II uses (pop, max_gen, mating,
                                  * mutation, mutation_rate, etas, seed), generation, the extras:
                                  * ms_ckpt_extra_number / ms_ckpt_extra_uint read them typed */
    uint32_t n_obj;
} ms_nsga2_ckpt_header;

/* Write the state of a started run (temp + fsync + rename); 0, or -1 with errno (EINVAL: an extra
 * key or value empty, with a blank or a line end, or too many). */
int ms_nsga2_ckpt_write(const char *path, const ms_nsga2 *a, const char *problem, const ms_ckpt_kv *extra,
                        uint32_t n_extra);

/* Read the settings part; 0, or -1 with a message (file, line, record) in err. */
int ms_nsga2_ckpt_read_header(const char *path, ms_nsga2_ckpt_header *h, char *err, size_t err_len);

/* Restore the state into a (initialised with the header's settings and a problem with its n_genes
 * and n_obj); 0, or -1 with a message in err (a's population then undefined: do not run it). */
int ms_nsga2_ckpt_read_state(const char *path, ms_nsga2 *a, char *err, size_t err_len);

/* The two reads on the text of a checkpoint (name used in messages). */
int ms_nsga2_ckpt_parse_header(const char *text, const char *name, ms_nsga2_ckpt_header *h, char *err,
                               size_t err_len);
int ms_nsga2_ckpt_parse_state(const char *text, const char *name, ms_nsga2 *a, char *err, size_t err_len);

/* The extras: ms_ckpt_extra(&h->ga, key), ms_ckpt_extra_number, ms_ckpt_extra_uint. */

#endif
