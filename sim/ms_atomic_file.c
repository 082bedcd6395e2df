/* ms_atomic_file.c - see ms_atomic_file.h. */
#include "ms_atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *ms_file_kind(unsigned mode)
{
    const mode_t m = (mode_t)mode;
    if (S_ISLNK(m))
        return "a symbolic link";
    if (S_ISDIR(m))
        return "a directory";
    if (S_ISFIFO(m))
        return "a FIFO";
    if (S_ISCHR(m))
        return "a character device";
    if (S_ISBLK(m))
        return "a block device";
    if (S_ISSOCK(m))
        return "a socket";
    return S_ISREG(m) ? "a regular file" : "not a regular file";
}

/* 0 when the target is absent or a regular file (lstat: links are not followed). */
static int target_ok(const char *path, mode_t *mode)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return errno == ENOENT ? 0 : -1;
    *mode = st.st_mode;
    if (S_ISREG(st.st_mode))
        return 0;
    errno = MS_ATOMIC_E_NOT_REGULAR;
    return -1;
}

int ms_atomic_check_target(const char *path, char *why, size_t len)
{
    const size_t n = path ? strlen(path) : 0;
    if (n == 0 || n >= MS_ATOMIC_PATH_MAX) {
        errno = n ? ENAMETOOLONG : EINVAL;
        if (why && len)
            snprintf(why, len, "%s", n ? "path too long (allowed: fewer than 4096 bytes)" : "empty path");
        return -1;
    }
    mode_t m = 0;
    if (target_ok(path, &m) != 0) {
        const int e = errno;
        if (why && len) {
            if (e == MS_ATOMIC_E_NOT_REGULAR)
                snprintf(why, len, "exists and is %s: not replaced (allowed: a new path or a regular file)",
                         ms_file_kind(m));
            else
                snprintf(why, len, "%s", strerror(e));
        }
        errno = e;
        return -1;
    }
    /* the directory must exist and be one (a missing one would fail only at the end) */
    char dir[MS_ATOMIC_PATH_MAX];
    memcpy(dir, path, n + 1);
    char *slash = strrchr(dir, '/');
    if (slash == dir)
        dir[1] = '\0';
    else if (slash)
        *slash = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    struct stat st;
    const int got = stat(dir, &st);
    const int e = got != 0 ? errno : ENOTDIR;
    if (got != 0 || !S_ISDIR(st.st_mode)) {
        if (why && len)
            snprintf(why, len, "directory %s: %s", dir, strerror(e));
        errno = e;
        return -1;
    }
    return 0;
}

int ms_atomic_open(ms_atomic_file *af, const char *path)
{
    af->f = NULL;
    af->path[0] = af->tmp[0] = '\0';
    const size_t n = path ? strlen(path) : 0;
    if (n == 0 || n >= sizeof af->path) {
        errno = n ? ENAMETOOLONG : EINVAL;
        return -1;
    }
    mode_t m = 0;
    if (target_ok(path, &m) != 0)
        return -1;
    memcpy(af->path, path, n + 1);
    /* O_EXCL with a pid and a retry counter instead of mkstemp: mkstemp would
     * create the file 0600, a plain fopen() gives 0666 minus the umask, which
     * is what users of the written files expect.  O_NOFOLLOW: a link planted
     * at the temp name is not written through. */
    int fd = -1;
    for (int k = 0; k < 100 && fd < 0; k++) {
        snprintf(af->tmp, sizeof af->tmp, "%s.tmp.%ld.%d", path, (long)getpid(), k);
        fd = open(af->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        if (errno == EEXIST)
            errno = EAGAIN;   /* 100 temp names taken: not the refusal code */
        af->tmp[0] = '\0';
        return -1;
    }
    af->f = fdopen(fd, "w");
    if (!af->f) {
        const int e = errno;
        close(fd);
        unlink(af->tmp);
        af->tmp[0] = '\0';
        errno = e;
        return -1;
    }
    return 0;
}

int ms_atomic_commit(ms_atomic_file *af)
{
    if (!af->f) {
        errno = EBADF;
        return -1;
    }
    errno = 0;
    int bad = ferror(af->f);
    if (fflush(af->f) != 0 || fsync(fileno(af->f)) != 0)
        bad = 1;
    int e = errno;
    if (fclose(af->f) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    af->f = NULL;
    mode_t m = 0;
    if (!bad && target_ok(af->path, &m) != 0) {
        bad = 1;
        e = errno;
    }
    if (!bad && rename(af->tmp, af->path) != 0) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        unlink(af->tmp);
        af->tmp[0] = '\0';
        errno = e ? e : EIO;
        return -1;
    }
    af->tmp[0] = '\0';
    return 0;
}

void ms_atomic_abort(ms_atomic_file *af)
{
    if (af->f) {
        fclose(af->f);
        af->f = NULL;
    }
    if (af->tmp[0]) {
        unlink(af->tmp);
        af->tmp[0] = '\0';
    }
}

const char *ms_atomic_strerror(int e)
{
    if (e == MS_ATOMIC_E_NOT_REGULAR)
        return "exists and is not a regular file (a symbolic link, directory, FIFO or device is never "
               "replaced)";
    return strerror(e);
}

/* The pid of a temp-file name "<name>.tmp.<pid>.<k>", or 0 when it is not one. */
static long temp_pid(const char *name)
{
    const char *t = NULL;
    for (const char *p = strstr(name, ".tmp."); p; p = strstr(p + 1, ".tmp."))
        t = p;   /* the last ".tmp." */
    if (!t || t == name)
        return 0;
    const char *p = t + 5;
    long pid = 0;
    int nd = 0;
    for (; *p >= '0' && *p <= '9' && nd < 10; p++, nd++)
        pid = pid * 10 + (*p - '0');
    if (nd == 0 || *p != '.')
        return 0;
    p++;
    if (!(*p >= '0' && *p <= '9'))
        return 0;
    while (*p >= '0' && *p <= '9')
        p++;
    return *p ? 0 : pid;
}

int ms_atomic_clean_stale(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int removed = 0;
    const long self = (long)getpid();
    const struct dirent *e;
    char path[MS_ATOMIC_PATH_MAX + 300];
    while ((e = readdir(d)) != NULL) {
        const long pid = temp_pid(e->d_name);
        if (pid <= 0 || pid == self)
            continue;
        /* ESRCH: no such process.  EPERM means it exists (another user's): kept. */
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
            continue;
        if (snprintf(path, sizeof path, "%s/%s", dir, e->d_name) >= (int)sizeof path)
            continue;
        struct stat st;
        if (lstat(path, &st) == 0 && S_ISREG(st.st_mode) && unlink(path) == 0)
            removed++;
    }
    closedir(d);
    return removed;
}

FILE *ms_atomic_begin(ms_atomic_file *af, const char *path, int args_ok)
{
    af->f = NULL;
    if (!args_ok) {
        errno = EINVAL;
        return NULL;
    }
    return ms_atomic_open(af, path) == 0 ? af->f : NULL;
}
