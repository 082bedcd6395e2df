/* kill_shim.c - LD_PRELOAD library for tests/ga/test_kill_resume.sh: kills the
 * process (SIGKILL, as a crash or `kill -9` would) at a chosen file-system
 * event, so a test can stop a run at every point where the files it leaves
 * change.  Events are the calls that change what is on disk or about to be:
 * open with O_CREAT, fopen for writing, fflush, fsync, rename, unlink, mkdir.
 *   MS_KILL_BEFORE=N  kill just before the N-th event (1-based)
 *   MS_KILL_AFTER=N   kill just after the N-th event
 *   MS_KILL_COUNT=F   at exit, write the number of events to file F
 * Test-side only (never linked into a product program). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

/* The real function, looked up once: typedef NAME_fn first. */
#define REAL(name) static name##_fn *real_##name; if (!real_##name) real_##name = (name##_fn *)dlsym(RTLD_NEXT, #name)

typedef int rename_fn(const char *, const char *);
typedef int unlink_fn(const char *);
typedef int mkdir_fn(const char *, mode_t);
typedef int fsync_fn(int);
typedef int fflush_fn(FILE *);
typedef FILE *fopen_fn(const char *, const char *);
typedef int open_fn(const char *, int, ...);

static long g_events, g_before = -1, g_after = -1;

__attribute__((constructor)) static void shim_init(void)
{
    const char *b = getenv("MS_KILL_BEFORE"), *a = getenv("MS_KILL_AFTER");
    if (b)
        g_before = strtol(b, NULL, 10);
    if (a)
        g_after = strtol(a, NULL, 10);
}

__attribute__((destructor)) static void shim_fini(void)
{
    const char *f = getenv("MS_KILL_COUNT");
    if (!f)
        return;
    fopen_fn *real = (fopen_fn *)dlsym(RTLD_NEXT, "fopen");
    FILE *o = real ? real(f, "w") : NULL;
    if (o) {
        fprintf(o, "%ld\n", g_events);
        fclose(o);
    }
}

static void before(void)
{
    g_events++;
    if (g_events == g_before)
        raise(SIGKILL);
}

static void after(void)
{
    if (g_events == g_after)
        raise(SIGKILL);
}


int rename(const char *a, const char *b)
{
    REAL(rename);
    before();
    const int r = real_rename(a, b);
    after();
    return r;
}

int unlink(const char *p)
{
    REAL(unlink);
    before();
    const int r = real_unlink(p);
    after();
    return r;
}

int mkdir(const char *p, mode_t m)
{
    REAL(mkdir);
    before();
    const int r = real_mkdir(p, m);
    after();
    return r;
}

int fsync(int fd)
{
    REAL(fsync);
    before();
    const int r = real_fsync(fd);
    after();
    return r;
}

int fflush(FILE *f)
{
    REAL(fflush);
    if (!f || f == stdout || f == stderr)
        return real_fflush(f);
    before();
    const int r = real_fflush(f);
    after();
    return r;
}

FILE *fopen(const char *p, const char *mode)
{
    REAL(fopen);
    const int writes = mode[0] == 'w' || mode[0] == 'a';
    if (writes)
        before();
    FILE *f = real_fopen(p, mode);
    if (writes)
        after();
    return f;
}

static int open_common(const char *name, const char *p, int flags, mode_t m)
{
    static open_fn *real_open, *real_open64;
    open_fn **slot = name[4] ? &real_open64 : &real_open;
    if (!*slot)
        *slot = (open_fn *)dlsym(RTLD_NEXT, name);
    if (!(flags & O_CREAT))
        return (*slot)(p, flags, m);
    before();
    const int r = (*slot)(p, flags, m);
    after();
    return r;
}

int open(const char *p, int flags, ...)
{
    mode_t m = 0;
    if (flags & O_CREAT) {
        va_list ap;
        va_start(ap, flags);
        m = (mode_t)va_arg(ap, int);
        va_end(ap);
    }
    return open_common("open", p, flags, m);
}

int open64(const char *p, int flags, ...)
{
    mode_t m = 0;
    if (flags & O_CREAT) {
        va_list ap;
        va_start(ap, flags);
        m = (mode_t)va_arg(ap, int);
        va_end(ap);
    }
    return open_common("open64", p, flags, m);
}
