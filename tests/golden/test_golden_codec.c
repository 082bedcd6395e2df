/* test_golden_codec.c - the codec's golden lines equal tests/golden/codec_golden.txt
 * byte for byte; with --print, write the lines to stdout (to regenerate the file). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "golden_codec.h"
#include "ms_test.h"

#define GOLDEN "tests/golden/codec_golden.txt"

typedef struct {
    char *buf;
    size_t n, cap;
} text;

static void collect(void *ctx, const char *line)
{
    text *t = ctx;
    size_t k = strlen(line);
    if (t->n + k + 2 > t->cap) {
        size_t cap = (t->cap + k + 2) * 2;
        char *nb = realloc(t->buf, cap);
        if (!nb)
            abort();
        t->buf = nb;
        t->cap = cap;
    }
    memcpy(t->buf + t->n, line, k);
    t->n += k;
    t->buf[t->n++] = '\n';
    t->buf[t->n] = '\0';
}

static void print_line(void *ctx, const char *line)
{
    (void)ctx;
    puts(line);
}

static void test_codec_golden(void)
{
    text t = { NULL, 0, 0 };
    ms_golden_codec_emit(collect, &t);
    FILE *f = fopen(GOLDEN, "rb");
    MS_CHECK_MSG(f != NULL, "cannot open %s (run from the repository root)", GOLDEN);
    if (!f) {
        free(t.buf);
        return;
    }
    static char want[1 << 16];
    size_t n = fread(want, 1, sizeof want - 1, f);
    fclose(f);
    want[n] = '\0';
    size_t i = 0, line = 1;
    while (i < n && i < t.n && want[i] == t.buf[i]) {
        if (want[i] == '\n')
            line++;
        i++;
    }
    MS_CHECK_MSG(i == n && i == t.n, "%s differs at line %zu (byte %zu of %zu/%zu); regenerate with "
                 "build/tests/golden/test_golden_codec --print > %s after checking why", GOLDEN, line, i, n, t.n, GOLDEN);
    free(t.buf);
}

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "--print")) {
        ms_golden_codec_emit(print_line, NULL);
        return 0;
    }
    MS_RUN(test_codec_golden);
    return ms_test_finish();
}
