/* ms_bench.h - helpers of the benchmark programs (make bench; host only, POSIX). */
#ifndef MS_BENCH_H
#define MS_BENCH_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Instructions per step of function fn, counted by callgrind on this very
 * program re-run as "<self> --steps <steps> <extra>" (the program's child
 * mode runs the steps and exits); 0 when valgrind is not available. */
static inline double ms_bench_callgrind_per_step(const char *fn, long steps, const char *extra)
{
    char self[4096];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0)
        return 0;
    self[n] = '\0';
    if (system("valgrind --version > /dev/null 2>&1") != 0)
        return 0;
    char out[] = "/tmp/ms_bench_cg_XXXXXX";
    int fd = mkstemp(out);
    if (fd < 0)
        return 0;
    close(fd);
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "valgrind --tool=callgrind --callgrind-out-file=%s --toggle-collect=%s '%s' --steps %ld %s "
             "> /dev/null 2>&1",
             out, fn, self, steps, extra ? extra : "");
    double ir = 0;
    if (system(cmd) == 0) {
        FILE *f = fopen(out, "r");
        char line[512];
        while (f && fgets(line, sizeof line, f)) {
            if (!strncmp(line, "totals:", 7) || !strncmp(line, "summary:", 8)) {
                ir = strtod(strchr(line, ':') + 1, NULL);
                break;
            }
        }
        if (f)
            fclose(f);
    }
    remove(out);
    return ir / (double)steps;
}

#endif
