/* ms_ckpt.h - GA checkpoint files: the complete state after a generation.
 *
 * A versioned plain-text file ("multisteer-ga-checkpoint 2" first line), one
 * "key value..." record per line: the settings, the caller's own settings
 * (free key/value pairs, e.g. the fitness biases), the generator state, the
 * counters, the per-generation statistics and the ranked population, and last
 * "end <checksum>": the FNV-1a 64-bit hash (16 hex digits) of every byte
 * before that line.  Every double is written as a C99 hex float (%a), so
 * reading restores it bit for bit and a resumed run continues exactly as the
 * uninterrupted one would.  Written to a temporary file, fsync'ed, then
 * renamed: a kill at any moment leaves either the previous or the new
 * checkpoint, never half of one.
 *
 * Nothing in a checkpoint is half-believed: the reader checks the version and
 * the checksum before anything else (a cut, flipped or edited byte is
 * refused), then every record: each at most once, every value in its range
 * (settings as ms_ga_check allows them, fitness finite or -inf, violations
 * >= 0, genes finite, inside the problem's bounds and on its grid), the
 * population ranked, the statistics of the last generation and the counters
 * equal to what the population and the settings give.  The checksum detects
 * corruption and accidental edits; it is not a signature.
 *
 * Resume in two phases: ms_ckpt_read_header() gives the settings so the caller
 * can rebuild the problem and size the memory, ms_ga_init() with them, then
 * ms_ckpt_read_state() fills the population and counters.  The caller may
 * raise max_gen (continue a run beyond its old generation limit); every other
 * setting must be the checkpoint's.
 */
#ifndef MS_CKPT_H
#define MS_CKPT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "ms_atomic_file.h"
#include "ms_ga.h"

#define MS_CKPT_VERSION 2
#define MS_CKPT_MAX_EXTRA 32u
#define MS_CKPT_MAX_BYTES (128u << 20)   /* 10^6 generations of statistics fit */

typedef struct {
    char key[32];               /* no spaces */
    char value[1024];           /* no line end, no leading or trailing blank */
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
 * -1 with errno set on an I/O error (ms_atomic_strerror), EINVAL when an extra key or
 * value is empty, has a blank or a line end, or does not fit (n_extra <= MS_CKPT_MAX_EXTRA). */
int ms_ckpt_write(const char *path, const ms_ga *ga, const char *problem,
                  const ms_ckpt_kv *extra, uint32_t n_extra);

/* Read the settings part of the file at path (ms_textfile's input policy, at
 * most MS_CKPT_MAX_BYTES); 0 on success, else -1 and a message (line, field) in err. */
int ms_ckpt_read_header(const char *path, ms_ckpt_header *h, char *err, size_t err_len);

/* Restore the state into ga (initialised with the header's settings, max_gen
 * possibly raised, and a problem with the header's n_genes); 0 on success,
 * else -1 and a message in err (ga's population then undefined: do not run it). */
int ms_ckpt_read_state(const char *path, ms_ga *ga, char *err, size_t err_len);

/* The two reads on the text of a checkpoint (name used in messages). */
int ms_ckpt_parse_header(const char *text, const char *name, ms_ckpt_header *h, char *err, size_t err_len);
int ms_ckpt_parse_state(const char *text, const char *name, ms_ga *ga, char *err, size_t err_len);

/* ---- the framing, shared by every checkpoint-like state file (ms_nsga2_ckpt.h, steeropt front's
 * front_checks.txt): first line "MAGIC VERSION", last line "end <16 hex digits>", the FNV-1a
 * 64-bit hash of every byte before it. */

#define MS_CKPT_FNV_START 1469598103934665603ull

/* FNV-1a, 64 bit, over n bytes, continuing from h (MS_CKPT_FNV_START to begin). */
uint64_t ms_ckpt_fnv1a(uint64_t h, const void *data, size_t n);

/* A writer that hashes what it writes (start it as {f, MS_CKPT_FNV_START, 0}). */
typedef struct {
    FILE *f;
    uint64_t hash;
    int bad;                    /* a write failed or a line did not fit 8191 bytes */
} ms_ckpt_writer;

/* Write one formatted piece (at most 8191 bytes) and hash it. */
void ms_ckpt_put(ms_ckpt_writer *w, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Write the "end <hash>" line and commit af (ms_atomic_commit); 0, or -1 with errno (EIO when a
 * write failed; af is then aborted, the old file kept). */
int ms_ckpt_commit(ms_ckpt_writer *w, ms_atomic_file *af);

/* Check the text of a framed file before anything in it is believed: the first line is
 * "magic version" (what names the kind in messages; old_hint is added when the file is version 1
 * and version is higher), the text ends with a line end, its last line is "end <16 hex digits>"
 * and the hash matches.  0 with *body_end at the start of the "end" line, or -1 with the reason
 * (name, line) in err. */
int ms_ckpt_verify(const char *text, const char *name, const char *magic, const char *what, int version,
                   const char *old_hint, const char **body_end, char *err, size_t err_len);

/* The text of a checkpoint-sized file (at most MS_CKPT_MAX_BYTES) read under the input policy,
 * its path made visible into vis for messages; a malloc'd string, or NULL with err. */
char *ms_ckpt_read_text(const char *path, char *vis, size_t vis_len, char *err, size_t err_len);

/* A C99 hex float as %a writes it ([-]0xH[.H*]p[+-]D, finite), or "-inf" when neg_inf, "inf" when
 * pos_inf; never NaN, never decimal.  0 with *v, or -1. */
int ms_ckpt_hex(const char *s, int neg_inf, int pos_inf, double *v);

/* Value of key in the header's extra pairs, or NULL. */
const char *ms_ckpt_extra(const ms_ckpt_header *h, const char *key);

/* The extra key as a decimal number in lo..hi: 0 into *v, 1 when the key is
 * absent (*v untouched), -1 with "checkpoint extra KEY = 'V' (allowed: ...)" in err. */
int ms_ckpt_extra_number(const ms_ckpt_header *h, const char *key, double lo, double hi, double *v, char *err,
                         size_t err_len);

/* The extra key as an unsigned decimal integer in lo..hi: as ms_ckpt_extra_number. */
int ms_ckpt_extra_uint(const ms_ckpt_header *h, const char *key, uint64_t lo, uint64_t hi, uint64_t *v,
                       char *err, size_t err_len);

#endif
