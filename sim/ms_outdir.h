/* ms_outdir.h - an output directory for one run at a time (the output policy,
 * docs/DEVELOPING.md "Output policy").
 *
 * ms_outdir_open() creates the directory and its parents, refuses a path that
 * is not a directory, takes an exclusive lock on it (a POSIX record lock on
 * DIR/.multisteer.lock, which holds the owner's pid for people), and removes
 * the temp files that killed writers left there (ms_atomic_clean_stale).  A
 * second run on the same directory fails at once, naming the process that
 * holds it.  The kernel drops the lock when its process ends, however it ends:
 * a killed run leaves no stale lock (the file stays, unlocked, and is reused).
 * The lock is advisory (other programs may still write there) and, being a
 * record lock, belongs to the process: take it once per directory.
 */
#ifndef MS_OUTDIR_H
#define MS_OUTDIR_H

#include <stddef.h>

#define MS_OUTDIR_LOCK_NAME ".multisteer.lock"

typedef struct {
    int fd;          /* the lock file, -1 when not held */
    int stale_removed; /* temp files of dead processes removed at open */
} ms_outdir;

/* Create dir (and parents), lock it and clean it; 0, or -1 with "DIR: why"
 * (cannot create, not a directory, path too long, in use by process N) in err. */
int ms_outdir_open(ms_outdir *o, const char *dir, char *err, size_t errlen);

/* Release the lock (also released when the process ends).  Safe to call twice. */
void ms_outdir_close(ms_outdir *o);

#endif
