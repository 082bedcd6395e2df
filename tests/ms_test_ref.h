/* ms_test_ref.h - committed reference files of generated text (golden vectors, the rigid model):
 * the command line every such test takes, where generated text and the file first differ, and
 * the temp-file-plus-rename rewrite after an intended change.  Host tests only. */
#ifndef MS_TEST_REF_H
#define MS_TEST_REF_H

#include <stdio.h>
#include <string.h>

/* [--write] [--file PATH] [--help]: sets *write and *file; -1 to go on, else the exit code
 * (0 after --help, 2 for anything else, named). what says what is compared, for --help. */
static inline int ms_test_ref_args(int argc, char **argv, const char *what, const char *default_file,
                                   int *write, const char **file)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--write") == 0) {
            *write = 1;
        } else if (strcmp(argv[i], "--file") == 0 && i + 1 < argc) {
            *file = argv[++i];
        } else if (strcmp(argv[i], "--help") == 0) {
            printf("usage: %s [--write] [--file PATH]\n"
                   "  compare %s with PATH (default %s);\n"
                   "  --write regenerates PATH (temp file + rename) after an intended change.\n",
                   argv[0], what, default_file);
            return 0;
        } else {
            fprintf(stderr, "%s: unknown argument '%s' (allowed: --write, --file PATH, --help)\n", argv[0], argv[i]);
            return 2;
        }
    }
    return -1;
}

/* The 1-based line of the first byte where a and b differ (or where the shorter one ends). */
static inline size_t ms_test_ref_diff_line(const char *a, size_t alen, const char *b, size_t blen)
{
    size_t line = 1;
    for (size_t i = 0; i < alen && i < blen && a[i] == b[i]; i++)
        if (a[i] == '\n')
            line++;
    return line;
}

/* Replace path by len bytes of buf through path.tmp and a rename; 0, or 1 with a message
 * naming prog and the file. */
static inline int ms_test_ref_write(const char *prog, const char *path, const char *buf, size_t len)
{
    char tmp[4096];
    const int n = snprintf(tmp, sizeof tmp, "%s.tmp", path);
    if (n < 0 || (size_t)n >= sizeof tmp) {
        fprintf(stderr, "%s: path too long: %s\n", prog, path);
        return 1;
    }
    FILE *f = fopen(tmp, "wb");
    if (!f || fwrite(buf, 1, len, f) != len || fclose(f) != 0) {
        fprintf(stderr, "%s: cannot write %s\n", prog, tmp);
        return 1;
    }
    if (rename(tmp, path) != 0) {
        fprintf(stderr, "%s: cannot rename %s to %s\n", prog, tmp, path);
        return 1;
    }
    return 0;
}

#endif
