/* ms_atomic_file.c - see ms_atomic_file.h. */
#include "ms_atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int ms_atomic_open(ms_atomic_file *af, const char *path)
{
    af->f = NULL;
    af->path[0] = af->tmp[0] = '\0';
    const size_t n = path ? strlen(path) : 0;
    if (n == 0 || n >= sizeof af->path) {
        errno = n ? ENAMETOOLONG : EINVAL;
        return -1;
    }
    memcpy(af->path, path, n + 1);
    /* O_EXCL with a pid and a retry counter instead of mkstemp: mkstemp would
     * create the file 0600, a plain fopen() gives 0666 minus the umask, which
     * is what users of the written files expect. */
    int fd = -1;
    for (int k = 0; k < 100 && fd < 0; k++) {
        snprintf(af->tmp, sizeof af->tmp, "%s.tmp.%ld.%d", path, (long)getpid(), k);
        fd = open(af->tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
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

FILE *ms_atomic_begin(ms_atomic_file *af, const char *path, int args_ok)
{
    af->f = NULL;
    if (!args_ok) {
        errno = EINVAL;
        return NULL;
    }
    return ms_atomic_open(af, path) == 0 ? af->f : NULL;
}
