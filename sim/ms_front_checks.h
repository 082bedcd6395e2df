/* ms_front_checks.h - the reader of steeropt front's front_checks.txt: the lane-change checks of a
 * front's points, resumable and mergeable (docs/optimiser.md, "The trade-off front").
 *
 * The file is framed as a checkpoint (ms_ckpt_verify: "multisteer-front-checks 2" first, "end
 * <FNV-1a 64>" last, checked before any record is believed) and holds the study it belongs to
 * (front <hash of its checkpoint.txt>, dlc_budget, margin_mm, shard I/N, points), each once, then
 * one record per point checked:
 *   check K PASSED COST EVALS GA_GENS GA_EVALS GA_TERM GA_COST REFINED POLISH_EVALS 8 G1 .. G8
 * (decimal integers digits only, doubles as C99 hex floats, GA_TERM a termination name).  Every
 * record is range-checked against the study the reader expects (the points, the budget, the
 * shard) before it is used; an error names the file, the line, the field, its value and what is
 * allowed.  The writer is steeropt front's (targets/desktop/steeropt_front.c).
 */
#ifndef MS_FRONT_CHECKS_H
#define MS_FRONT_CHECKS_H

#include <stddef.h>
#include <stdint.h>

#include "ms_dlc_search.h"
#include "ms_shard.h"

#define MS_FRONT_CHECKS_MAGIC "multisteer-front-checks"
#define MS_FRONT_CHECKS_VERSION 2

/* One point's check: done, and the search's result. */
typedef struct {
    int done;
    ms_dlc_search_result r;
} ms_front_check;

/* What the checks must belong to. */
typedef struct {
    uint64_t front_hash;   /* FNV-1a 64 of the study's checkpoint.txt */
    uint64_t dlc_budget;
    double margin_mm;
    uint32_t n_front;      /* points of the front (chk has this many entries) */
} ms_front_checks_study;

/* Parse text (a whole front_checks.txt, NUL-terminated; modified: cut at its "end" line), named
 * name in messages, against study st: the file's shard into *sh and every record into chk
 * (st->n_front entries) unless that point is done already.  With owner (not NULL) the file must be
 * that shard's, every record the shard's and no point twice.  0, or -1 with the reason in err. */
int ms_front_checks_parse(char *text, const char *name, const ms_front_checks_study *st, const ms_shard *owner,
                          ms_shard *sh, ms_front_check *chk, char *err, size_t errlen);

/* ms_front_checks_parse on the file at path (read under the input policy, at most
 * MS_CKPT_MAX_BYTES).  0 read, 1 absent, -1 with the reason in err. */
int ms_front_checks_read(const char *path, const ms_front_checks_study *st, const ms_shard *owner, ms_shard *sh,
                         ms_front_check *chk, char *err, size_t errlen);

#endif
