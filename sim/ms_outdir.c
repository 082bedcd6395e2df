/* ms_outdir.c - see ms_outdir.h. */
#include "ms_outdir.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ms_atomic_file.h"
#include "ms_textfile.h"

/* mkdir -p; 0, or -1 with errno (ENOTDIR when a component is not a directory). */
static int make_dirs(char *buf)
{
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            const int r = mkdir(buf, 0777);
            const int e = errno;
            *p = '/';
            if (r != 0 && e != EEXIST) {
                errno = e;
                return -1;
            }
        }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return -1;
    struct stat st;
    if (stat(buf, &st) != 0)
        return -1;
    if (!S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

int ms_outdir_open(ms_outdir *o, const char *dir, char *err, size_t errlen)
{
    o->fd = -1;
    o->stale_removed = 0;
    char vis[600];
    ms_text_visible(dir ? dir : "", vis, sizeof vis);
    char buf[MS_ATOMIC_PATH_MAX];
    const size_t n = dir ? strlen(dir) : 0;
    /* the lock file and every output inside must fit too: refuse, never cut */
    if (n == 0 || n + sizeof MS_OUTDIR_LOCK_NAME + 64 >= sizeof buf) {
        snprintf(err, errlen, "%s: %s", vis,
                 n ? "path too long (allowed: fewer than 4000 bytes)" : "empty path");
        return -1;
    }
    memcpy(buf, dir, n + 1);
    if (make_dirs(buf) != 0) {
        snprintf(err, errlen, "%s: cannot create: %s", vis, strerror(errno));
        return -1;
    }
    char lock[MS_ATOMIC_PATH_MAX];
    snprintf(lock, sizeof lock, "%s/%s", dir, MS_OUTDIR_LOCK_NAME);
    const int fd = open(lock, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: cannot create its lock file %s: %s", vis, MS_OUTDIR_LOCK_NAME,
                 fd < 0 ? strerror(errno) : "not a regular file");
        if (fd >= 0)
            close(fd);
        return -1;
    }
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl) != 0) {
        const int e = errno;
        struct flock who;
        memset(&who, 0, sizeof who);
        who.l_type = F_WRLCK;
        who.l_whence = SEEK_SET;
        if ((e == EACCES || e == EAGAIN) && fcntl(fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK)
            snprintf(err, errlen, "%s: in use by another run (process %ld holds %s); wait for it to end or use "
                                  "another directory",
                     vis, (long)who.l_pid, MS_OUTDIR_LOCK_NAME);
        else
            snprintf(err, errlen, "%s: cannot lock %s: %s", vis, MS_OUTDIR_LOCK_NAME, strerror(e));
        close(fd);
        return -1;
    }
    /* the owner's pid, for people looking at the directory (the lock is what counts) */
    char pid[32];
    const int len = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)len, 0) != len) {
        /* informational only: the lock is held either way */
    }
    o->fd = fd;
    const int removed = ms_atomic_clean_stale(dir);
    o->stale_removed = removed > 0 ? removed : 0;
    return 0;
}

void ms_outdir_close(ms_outdir *o)
{
    if (o->fd >= 0) {
        close(o->fd);
        o->fd = -1;
    }
}
