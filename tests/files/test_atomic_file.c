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
    MS_CHECK_EQ_INT(ms_atomic_open(&af, path), 0);
    fputs("x\n", af.f);
    errno = 0;
    MS_CHECK_EQ_INT(ms_atomic_commit(&af), -1);
    MS_CHECK(errno != 0);
    MS_CHECK_EQ_INT(ms_test_temp_files(path), 0);
    MS_CHECK(access(inner, F_OK) == 0);
    remove(inner);
    rmdir(path);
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
    rmdir(dir);
    return ms_test_finish();
}
