/* ms_atomic_file.h - write a file so that a reader never sees it half-written.
 *
 * The content goes to a temp file in the target's directory (so the final
 * rename stays on one file system and is atomic), named
 * "<path>.tmp.<pid>.<k>" and created exclusively, so two writers (processes
 * or threads) never share one.  ms_atomic_commit() flushes, fsyncs, closes and
 * renames it onto <path>; on any failure the temp file is removed and <path>
 * keeps its old content (or stays absent).
 *
 *   ms_atomic_file af;
 *   if (ms_atomic_open(&af, path) != 0) ... errno says why
 *   fprintf(af.f, ...);
 *   if (ms_atomic_commit(&af) != 0) ... errno says why; nothing left behind
 */
#ifndef MS_ATOMIC_FILE_H
#define MS_ATOMIC_FILE_H

#include <stdio.h>

#define MS_ATOMIC_PATH_MAX 4096

typedef struct {
    FILE *f;                              /* the stream to write; NULL when not open */
    char path[MS_ATOMIC_PATH_MAX];        /* the target */
    char tmp[MS_ATOMIC_PATH_MAX + 48];    /* the temp file */
} ms_atomic_file;

/* Create the temp file for path and open af->f on it; 0, or -1 with errno
 * (ENAMETOOLONG when path has MS_ATOMIC_PATH_MAX or more bytes). */
int ms_atomic_open(ms_atomic_file *af, const char *path);

/* A writer's start: args_ok false (the caller's arguments are invalid) sets
 * errno EINVAL and returns NULL; else ms_atomic_open and af->f, or NULL with errno. */
FILE *ms_atomic_begin(ms_atomic_file *af, const char *path, int args_ok);

/* Flush, fsync, close and rename onto the target; 0, or -1 with errno (also
 * when a write to af->f failed earlier), temp file removed. */
int ms_atomic_commit(ms_atomic_file *af);

/* Close and remove the temp file; the target is untouched.  Safe to call twice. */
void ms_atomic_abort(ms_atomic_file *af);

#endif
