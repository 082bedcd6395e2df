/* test_atomic_file.c - sim/ms_atomic_file: temp file + fsync + rename. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ms_atomic_file.h"
#include "ms_test.h"
#include "ms_test_files.h"

static char dir[64];

static int slurp_eq(const char *path, const char *want)
{
    char buf[256];
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return strcmp(buf, want) == 0;
}

/* A new file appears only at commit, with the umask's permissions (not mkstemp's 0600). */
static void test_create(void)
{
    char path[128];
    snprintf(path, sizeof path, "%s/new.txt", dir);
    const mode_t old = umask(022);
    ms_atomic_file af;
    MS_CHECK_EQ_INT(ms_atomic_open(&af, path), 0);
    MS_CHECK(af.f != NULL);
    if (!af.f) {
        umask(old);
        return;
    }
    fprintf(af.f, "hello\n");
    MS_CHECK(access(path, F_OK) != 0);            /* not visible before commit */
    MS_CHECK_EQ_INT(ms_test_temp_files(path), 1);  /* the temp file sits next to it */
    MS_CHECK_EQ_INT(ms_atomic_commit(&af), 0);
    umask(old);
    MS_CHECK(slurp_eq(path, "hello\n"));
    MS_CHECK_EQ_INT(ms_test_temp_files(path), 0);
    struct stat st;
    MS_CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0644);
    remove(path);
}

/* Commit replaces an existing file; abort leaves it as it was. */
static void test_replace_and_abort(void)
{
    char path[128];
    snprintf(path, sizeof path, "%s/old.txt", dir);
    ms_atomic_file af;
    MS_CHECK_EQ_INT(ms_atomic_open(&af, path), 0);
    fputs("first\n", af.f);
    MS_CHECK_EQ_INT(ms_atomic_commit(&af), 0);
    MS_CHECK_EQ_INT(ms_atomic_open(&af, path), 0);
    fputs("second\n", af.f);
    MS_CHECK(slurp_eq(path, "first\n"));
    MS_CHECK_EQ_INT(ms_atomic_commit(&af), 0);
    MS_CHECK(slurp_eq(path, "second\n"));
    MS_CHECK_EQ_INT(ms_atomic_open(&af, path), 0);
    fputs("abandoned\n", af.f);
    ms_atomic_abort(&af);
    ms_atomic_abort(&af);  /* twice is harmless */
    MS_CHECK(af.f == NULL);
    MS_CHECK(slurp_eq(path, "second\n"));
    MS_CHECK_EQ_INT(ms_test_temp_files(path), 0);
    MS_CHECK_EQ_INT(ms_atomic_commit(&af), -1);   /* nothing open any more */
    remove(path);
}

/* Two writers of one path at the same time get separate temp files. */
static void test_two_writers(void)
{
    char path[128];
    snprintf(path, sizeof path, "%s/two.txt", dir);
    ms_atomic_file a, b;
    MS_CHECK_EQ_INT(ms_atomic_open(&a, path), 0);
    MS_CHECK_EQ_INT(ms_atomic_open(&b, path), 0);
    MS_CHECK(strcmp(a.tmp, b.tmp) != 0);
    fputs("a\n", a.f);
    fputs("b\n", b.f);
    MS_CHECK_EQ_INT(ms_atomic_commit(&a), 0);
    MS_CHECK_EQ_INT(ms_atomic_commit(&b), 0);
    MS_CHECK(slurp_eq(path, "b\n"));
    MS_CHECK_EQ_INT(ms_test_temp_files(path), 0);
    remove(path);
}

/* Failures report errno and leave no temp file: a missing directory, a path
 * too long, a rename onto a non-empty directory. */
static void test_failures(void)
{
    ms_atomic_file af;
    errno = 0;
    MS_CHECK_EQ_INT(ms_atomic_open(&af, "/nonexistent-dir-ms/x.txt"), -1);
    MS_CHECK_EQ_INT(errno, ENOENT);
    MS_CHECK(af.f == NULL);
    char *longp = malloc(MS_ATOMIC_PATH_MAX + 10);
    MS_CHECK(longp != NULL);
    if (longp) {
        memset(longp, 'a', MS_ATOMIC_PATH_MAX + 9);
        longp[MS_ATOMIC_PATH_MAX + 9] = '\0';
        errno = 0;
        MS_CHECK_EQ_INT(ms_atomic_open(&af, longp), -1);
        MS_CHECK_EQ_INT(errno, ENAMETOOLONG);
        free(longp);
    }
    char path[128], inner[160];
    snprintf(path, sizeof path, "%s/adir", dir);
    snprintf(inner, sizeof inner, "%s/keep", path);
    MS_CHECK(mkdir(path, 0755) == 0);
    FILE *k = fopen(inner, "w");
    MS_CHECK(k != NULL);
    if (k)
        fclose(k);
    /* a directory at the path: refused at open (it used to fail only at the rename) */
    errno = 0;
    MS_CHECK_EQ_INT(ms_atomic_open(&af, path), -1);
    MS_CHECK_EQ_INT(errno, MS_ATOMIC_E_NOT_REGULAR);
    MS_CHECK_EQ_INT(ms_test_temp_files(path), 0);
    MS_CHECK(access(inner, F_OK) == 0);
    remove(inner);
    rmdir(path);
}

/* The output policy: nothing but a regular file is ever replaced.  A symbolic
 * link (to a file or dangling), a FIFO, a directory and a device at the path are
 * refused at open, named by ms_atomic_check_target, and left as they were;
 * /dev/null stays a device. */
static void test_not_regular_refused(void)
{
    char target[128], link[128], fifo[128], why[256];
    snprintf(target, sizeof target, "%s/real.txt", dir);
    snprintf(link, sizeof link, "%s/link.txt", dir);
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    FILE *t = fopen(target, "w");
    MS_CHECK(t != NULL);
    if (t) {
        fputs("keep\n", t);
        fclose(t);
    }
    MS_CHECK(symlink("real.txt", link) == 0);
    MS_CHECK(mkfifo(fifo, 0644) == 0);
    const char *const refused[] = {link, fifo, dir, "/dev/null"};
    const char *const kinds[] = {"symbolic link", "FIFO", "directory", "character device"};
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        ms_atomic_file af;
        errno = 0;
        MS_CHECK_MSG(ms_atomic_open(&af, refused[i]) == -1, "%s accepted as an output", refused[i]);
        MS_CHECK_EQ_INT(errno, MS_ATOMIC_E_NOT_REGULAR);
        MS_CHECK(af.f == NULL);
        MS_CHECK(strstr(ms_atomic_strerror(MS_ATOMIC_E_NOT_REGULAR), "not a regular file") != NULL);
        why[0] = '\0';
        MS_CHECK_EQ_INT(ms_atomic_check_target(refused[i], why, sizeof why), -1);
        MS_CHECK_MSG(strstr(why, kinds[i]) != NULL, "%s: '%s' does not say %s", refused[i], why, kinds[i]);
    }
    struct stat st;
    MS_CHECK(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    MS_CHECK(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
    MS_CHECK(stat("/dev/null", &st) == 0 && S_ISCHR(st.st_mode));
    MS_CHECK(slurp_eq(target, "keep\n"));
    MS_CHECK_EQ_INT(ms_test_temp_files(link), 0);
    /* a dangling link is refused too (the write would create its target) */
    char dangling[128];
    snprintf(dangling, sizeof dangling, "%s/dangling", dir);
    MS_CHECK(symlink("nowhere/x", dangling) == 0);
    MS_CHECK_EQ_INT(ms_atomic_check_target(dangling, why, sizeof why), -1);
    /* a regular file and a new path are fine; a missing directory is named */
    MS_CHECK_EQ_INT(ms_atomic_check_target(target, why, sizeof why), 0);
    char fresh[160];
    snprintf(fresh, sizeof fresh, "%s/fresh.txt", dir);
    MS_CHECK_EQ_INT(ms_atomic_check_target(fresh, why, sizeof why), 0);
    MS_CHECK_EQ_INT(ms_atomic_check_target("/nonexistent-dir-ms/x.txt", why, sizeof why), -1);
    MS_CHECK(strstr(why, "/nonexistent-dir-ms") != NULL);
    /* a link planted between open and commit is refused at the rename, the temp removed */
    ms_atomic_file af;
    MS_CHECK_EQ_INT(ms_atomic_open(&af, fresh), 0);
    if (af.f) {
        fputs("x\n", af.f);
        MS_CHECK(symlink("real.txt", fresh) == 0);
        errno = 0;
        MS_CHECK_EQ_INT(ms_atomic_commit(&af), -1);
        MS_CHECK_EQ_INT(errno, MS_ATOMIC_E_NOT_REGULAR);
        MS_CHECK(lstat(fresh, &st) == 0 && S_ISLNK(st.st_mode));
        MS_CHECK_EQ_INT(ms_test_temp_files(fresh), 0);
    }
    MS_CHECK(slurp_eq(target, "keep\n"));
    remove(fresh);
    remove(dangling);
    remove(link);
    remove(fifo);
    remove(target);
}

/* Temp files of dead processes are removed, those of live ones (and ours) kept. */
static void test_clean_stale(void)
{
    char dead[160], live[160], self[160], other[160];
    /* a pid that cannot exist: beyond the kernel's pid_max (at most 4194304) */
    snprintf(dead, sizeof dead, "%s/checkpoint.txt.tmp.%ld.0", dir, 99999999L);
    snprintf(live, sizeof live, "%s/checkpoint.txt.tmp.%ld.3", dir, (long)getppid());
    snprintf(self, sizeof self, "%s/best.cfg.tmp.%ld.0", dir, (long)getpid());
    snprintf(other, sizeof other, "%s/notes.tmp.txt", dir);
    const char *const all[] = {dead, live, self, other};
    for (size_t i = 0; i < 4; i++) {
        FILE *f = fopen(all[i], "w");
        MS_CHECK(f != NULL);
        if (f)
            fclose(f);
    }
    MS_CHECK_EQ_INT(ms_atomic_clean_stale(dir), 1);
    MS_CHECK(access(dead, F_OK) != 0);
    MS_CHECK(access(live, F_OK) == 0);
    MS_CHECK(access(self, F_OK) == 0);
    MS_CHECK(access(other, F_OK) == 0);
    MS_CHECK_EQ_INT(ms_atomic_clean_stale("/nonexistent-dir-ms"), -1);
    for (size_t i = 1; i < 4; i++)
        remove(all[i]);
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/ms_atomic_XXXXXX");
    if (!mkdtemp(dir)) {
        printf("FAIL atomic_file_setup: mkdtemp: %s\n", strerror(errno));
        return 1;
    }
    MS_RUN(test_create);
    MS_RUN(test_replace_and_abort);
    MS_RUN(test_two_writers);
    MS_RUN(test_failures);
    MS_RUN(test_not_regular_refused);
    MS_RUN(test_clean_stale);
    rmdir(dir);
    return ms_test_finish();
}
