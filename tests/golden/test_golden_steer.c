/* test_golden_steer.c - regenerate the steering core's golden vectors and
 * compare them byte for byte with the committed tests/golden/steer_golden.txt.
 *
 *   build/tests/test_golden_steer [--file PATH]          compare (the test)
 *   build/tests/test_golden_steer --write [--file PATH]  regenerate on purpose
 *
 * Run from the repository root (make test does).  The same comparison in the
 * -m32 build and on the ECU (tests/golden/golden_steer.c under QEMU) proves
 * the core bit-exact across targets.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "golden_steer.h"
#include "ms_test.h"
#include "ms_test_ref.h"

#define DEFAULT_FILE "tests/golden/steer_golden.txt"

typedef struct {
    char *buf;
    size_t len, cap;
    int oom;
} text_t;

static void collect(void *ctx, const char *line)
{
    text_t *t = ctx;
    size_t n = strlen(line);
    if (t->len + n + 2 > t->cap) {
        size_t cap = (t->cap ? t->cap * 2 : 65536) + n;
        char *b = realloc(t->buf, cap);
        if (!b) {
            t->oom = 1;
            return;
        }
        t->buf = b;
        t->cap = cap;
    }
    memcpy(t->buf + t->len, line, n);
    t->len += n;
    t->buf[t->len++] = '\n';
}

static text_t generate(void)
{
    text_t t = { 0 };
    ms_golden_steer_emit(collect, &t);
    return t;
}

static const char *g_file = DEFAULT_FILE;

static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    while (b) {
        size_t r = fread(b + n, 1, cap - n, f);
        n += r;
        if (n < cap)
            break;
        char *nb = realloc(b, cap * 2);
        if (!nb) {
            free(b);
            b = NULL;
            break;
        }
        b = nb;
        cap *= 2;
    }
    fclose(f);
    *len = n;
    return b;
}

static void test_golden_deterministic(void)
{
    text_t a = generate(), b = generate();
    MS_CHECK(!a.oom && !b.oom);
    MS_CHECK(a.len == b.len && memcmp(a.buf, b.buf, a.len) == 0);
    /* Sanity of the content itself: no init failure, a checksum line last. */
    MS_CHECK(a.len > 0 && strstr(a.buf, "\nerror ") == NULL);
    MS_CHECK(a.len > 0 && strstr(a.buf, "\nchecksum ") != NULL);
    free(a.buf);
    free(b.buf);
}

static void test_golden_matches_committed(void)
{
    size_t flen = 0;
    char *f = read_file(g_file, &flen);
    if (!f) {
        ms_test_failf(__FILE__, __LINE__, "cannot read %s (run from the repository root)", g_file);
        return;
    }
    text_t t = generate();
    if (t.len != flen || memcmp(t.buf, f, flen) != 0) {
        ms_test_failf(__FILE__, __LINE__,
                      "%s differs from the generated vectors at line %zu (sizes %zu vs %zu); if the change "
                      "is intended, rerun with --write and commit the file",
                      g_file, ms_test_ref_diff_line(f, flen, t.buf, t.len), flen, t.len);
    }
    free(t.buf);
    free(f);
}

static int write_golden(void)
{
    text_t t = generate();
    if (t.oom) {
        fprintf(stderr, "test_golden_steer: out of memory\n");
        return 1;
    }
    if (ms_test_ref_write("test_golden_steer", g_file, t.buf, t.len) != 0)
        return 1;
    printf("golden_file=%s\ngolden_bytes=%zu\n", g_file, t.len);
    free(t.buf);
    return 0;
}

int main(int argc, char **argv)
{
    int write = 0;
    const int rc = ms_test_ref_args(argc, argv, "the steering core's golden vectors", DEFAULT_FILE, &write, &g_file);
    if (rc >= 0)
        return rc;
    if (write)
        return write_golden();
    MS_RUN(test_golden_deterministic);
    MS_RUN(test_golden_matches_committed);
    return ms_test_finish();
}
