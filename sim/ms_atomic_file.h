/* ms_atomic_file.h - write a file so that a reader never sees it half-written,
 * and never replace anything that is not a regular file (the output policy,
 * docs/DEVELOPING.md "Output policy").
 *
 * The content goes to a temp file in the target's directory (so the final
 * rename stays on one file system and is atomic), named
 * "<path>.tmp.<pid>.<k>" and created exclusively, so two writers (processes
 * or threads) never share one.  ms_atomic_commit() flushes, fsyncs, closes and
 * renames it onto <path>; on any failure the temp file is removed and <path>
 * keeps its old content (or stays absent).
 *
 * The target must be absent or a regular file: a symbolic link (even to a
 * regular file), a directory, a FIFO, a device or a socket at the path is
 * refused (errno MS_ATOMIC_E_NOT_REGULAR), at open and again just before the
 * rename; a symbolic link is never followed, so a link planted at an output
 * path can neither be replaced nor redirect the write.  Write the real path.
 *
 *   ms_atomic_file af;
 *   if (ms_atomic_open(&af, path) != 0) ... ms_atomic_strerror(errno) says why
 *   fprintf(af.f, ...);
 *   if (ms_atomic_commit(&af) != 0) ... ms_atomic_strerror(errno) says why; nothing left behind
 */
#ifndef MS_ATOMIC_FILE_H
#define MS_ATOMIC_FILE_H

#include <errno.h>
#include <stddef.h>
#include <stdio.h>

#define MS_ATOMIC_PATH_MAX 4096

/* errno of a refused target (the path exists and is not a regular file). */
#define MS_ATOMIC_E_NOT_REGULAR EEXIST

typedef struct {
    FILE *f;                              /* the stream to write; NULL when not open */
    char path[MS_ATOMIC_PATH_MAX];        /* the target */
    char tmp[MS_ATOMIC_PATH_MAX + 48];    /* the temp file */
} ms_atomic_file;

/* 0 when path may be written (absent, or a regular file, and shorter than
 * MS_ATOMIC_PATH_MAX); -1 with errno (MS_ATOMIC_E_NOT_REGULAR, ENAMETOOLONG,
 * ENOENT for a missing directory, ...) and, when why is given, "is a symbolic
 * link (...)"-style text in why[len].  For checking outputs before a long run. */
int ms_atomic_check_target(const char *path, char *why, size_t len);

/* Create the temp file for path and open af->f on it; 0, or -1 with errno
 * (ENAMETOOLONG when path has MS_ATOMIC_PATH_MAX or more bytes,
 * MS_ATOMIC_E_NOT_REGULAR when the target is refused). */
int ms_atomic_open(ms_atomic_file *af, const char *path);

/* A writer's start: args_ok false (the caller's arguments are invalid) sets
 * errno EINVAL and returns NULL; else ms_atomic_open and af->f, or NULL with errno. */
FILE *ms_atomic_begin(ms_atomic_file *af, const char *path, int args_ok);

/* Flush, fsync, close and rename onto the target; 0, or -1 with errno (also
 * when a write to af->f failed earlier, or the target became something other
 * than a regular file), temp file removed. */
int ms_atomic_commit(ms_atomic_file *af);

/* Close and remove the temp file; the target is untouched.  Safe to call twice. */
void ms_atomic_abort(ms_atomic_file *af);

/* What a file of this st_mode is, for messages: "a symbolic link", "a
 * directory", "a FIFO", "a character device", ... (mode from lstat or stat). */
const char *ms_file_kind(unsigned mode);

/* The message for an errno of the functions above: strerror(e), except
 * MS_ATOMIC_E_NOT_REGULAR, which reads "exists and is not a regular file ...". */
const char *ms_atomic_strerror(int e);

/* Remove the temp files "<name>.tmp.<pid>.<k>" in dir whose process <pid> no
 * longer exists (left by a killed writer); files of live processes stay.
 * Returns the number removed, or -1 when dir cannot be read. */
int ms_atomic_clean_stale(const char *dir);

#endif
