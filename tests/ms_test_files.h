/* ms_test_files.h - file-system helpers for the tests (POSIX; host tests only). */
#ifndef MS_TEST_FILES_H
#define MS_TEST_FILES_H

#include <dirent.h>
#include <stdio.h>
#include <string.h>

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
