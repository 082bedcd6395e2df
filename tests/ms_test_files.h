/* ms_test_files.h - file-system helpers for the tests (POSIX; host tests only). */
#ifndef MS_TEST_FILES_H
#define MS_TEST_FILES_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The whole file at p as a NUL-terminated malloc'd string (caller frees); NULL on failure. */
static inline char *ms_test_slurp(const char *p)
{
    FILE *f = fopen(p, "rb");
    if (!f)
        return NULL;
    char *b = NULL;
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0)
        b = malloc((size_t)n + 1);
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    if (b)
        b[n] = '\0';
    fclose(f);
    return b;
}

/* 1 when the shell finds command `name` on PATH (for SKIPPED checks that need a tool). */
static inline int ms_test_tool_exists(const char *name)
{
    char cmd[160];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", name);
    return system(cmd) == 0;
}

/* Number of entries in path's directory named "<basename of path>.tmp*":
 * the temp files an atomic writer (sim/ms_atomic_file.h) may have left
 * behind; -1 when the directory cannot be read. */
static inline int ms_test_temp_files(const char *path)
{
    char dir[1024], prefix[300];
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    else
        snprintf(dir, sizeof dir, ".");
    snprintf(prefix, sizeof prefix, "%s.tmp", base);
    DIR *d = opendir(dir[0] ? dir : "/");
    if (!d)
        return -1;
    int n = 0;
    const struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strncmp(e->d_name, prefix, strlen(prefix)) == 0)
            n++;
    closedir(d);
    return n;
}

#endif
