/* test_textfile.c - sim/ms_textfile: the line parsing the parameter-file readers share. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ms_test.h"
#include "ms_textfile.h"

/* Lines come out without their '\n', empty ones included, the last one with or without '\n'. */
static void test_lines(void)
{
    const char *p = "a = 1\n\n  b\nlast";
    char line[16];
    MS_CHECK_EQ_INT(ms_text_next_line(&p, line, sizeof line), 1);
    MS_CHECK(!strcmp(line, "a = 1"));
    MS_CHECK_EQ_INT(ms_text_next_line(&p, line, sizeof line), 1);
    MS_CHECK(!strcmp(line, ""));
    MS_CHECK_EQ_INT(ms_text_next_line(&p, line, sizeof line), 1);
    MS_CHECK(!strcmp(line, "  b"));
    MS_CHECK_EQ_INT(ms_text_next_line(&p, line, sizeof line), 1);
    MS_CHECK(!strcmp(line, "last"));
    MS_CHECK_EQ_INT(ms_text_next_line(&p, line, sizeof line), 0);
    MS_CHECK_EQ_INT(ms_text_next_line(&p, line, sizeof line), 0);
}

/* A line of cap or more characters is refused, and reading goes on after it. */
static void test_long_line(void)
{
    const char *p = "0123456789abcdef\nok\n";
    char line[16];
    MS_CHECK_EQ_INT(ms_text_next_line(&p, line, sizeof line), -1);
    MS_CHECK_EQ_INT(ms_text_next_line(&p, line, sizeof line), 1);
    MS_CHECK(!strcmp(line, "ok"));
    const char *q = "0123456789abcde\n";   /* 15 characters fit in 16 */
    MS_CHECK_EQ_INT(ms_text_next_line(&q, line, sizeof line), 1);
    MS_CHECK_EQ_INT((int)strlen(line), 15);
}

static void test_trim_and_key_value(void)
{
    char a[] = " \t x y \r";
    MS_CHECK(!strcmp(ms_text_trim(a), "x y"));
    char b[] = "   ";
    MS_CHECK(!strcmp(ms_text_trim(b), ""));
    char c[] = "  LKY =  1.5 = 2 ";
    char *k = NULL, *v = NULL;
    MS_CHECK_EQ_INT(ms_text_key_value(c, &k, &v), 0);
    MS_CHECK(k && !strcmp(k, "LKY"));
    MS_CHECK(v && !strcmp(v, "1.5 = 2"));   /* split at the first '=' only */
    char d[] = "no equals sign";
    MS_CHECK_EQ_INT(ms_text_key_value(d, &k, &v), -1);
}

/* One number grammar: decimal only, nothing before or after it, finite. */
static void test_number(void)
{
    double v = 0;
    MS_CHECK_EQ_INT(ms_text_number("1.5", &v), 0);
    MS_CHECK_NEAR(v, 1.5, 0);
    MS_CHECK_EQ_INT(ms_text_number("-2e3", &v), 0);
    MS_CHECK_NEAR(v, -2000.0, 0);
    const char *const good[] = {"0", "+1", ".5", "5.", "-0.25E-2", "1e+3", "007"};
    const double want[] = {0, 1, 0.5, 5, -0.0025, 1000, 7};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        MS_CHECK_MSG(ms_text_number(good[i], &v) == 0, "'%s' refused", good[i]);
        MS_CHECK_NEAR(v, want[i], 0);
    }
    v = 7;
    const char *const bad[] = {"", "1.5x", "1.5 2", "1e999", "-1e999", "1e-400", "0x10", "0X1p4", "inf",
                               "-infinity", "nan", "NAN(1)", " 1", "1 ", "-2e3  ", ".", "e5", "1e", "1e+",
                               "++1", "1,5", "1_000"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        MS_CHECK_MSG(ms_text_number(bad[i], &v) == -1, "'%s' accepted as a number", bad[i]);
    MS_CHECK_NEAR(v, 7, 0);   /* untouched on failure */
}

static void test_uint(void)
{
    uint64_t v = 9;
    MS_CHECK_EQ_INT(ms_text_uint("4", 1, 6, &v), 0);
    MS_CHECK_EQ_INT(v, 4);
    MS_CHECK_EQ_INT(ms_text_uint("18446744073709551615", 0, UINT64_MAX, &v), 0);
    MS_CHECK(v == UINT64_MAX);
    const char *const bad[] = {"", "0x4", "+4", "-4", " 4", "4 ", "4.0", "18446744073709551616", "7"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        MS_CHECK_MSG(ms_text_uint(bad[i], 1, 6, &v) == -1, "'%s' accepted", bad[i]);
}

/* Lists: every item a number, blanks around items allowed, never cut: one item
 * too many is an error, however long the text. */
static void test_numbers(void)
{
    double v[8];
    MS_CHECK_EQ_INT(ms_text_numbers("-27, -13.7,13.7 ,27", v, 8), 4);
    MS_CHECK_NEAR(v[1], -13.7, 0);
    MS_CHECK_NEAR(v[3], 27, 0);
    MS_CHECK_EQ_INT(ms_text_numbers("1,2,3,4,5,6,7,8,9", v, 8), -1);
    MS_CHECK_EQ_INT(ms_text_numbers("1,,2", v, 8), -1);
    MS_CHECK_EQ_INT(ms_text_numbers("1,2,", v, 8), -1);
    MS_CHECK_EQ_INT(ms_text_numbers("", v, 8), -1);
    MS_CHECK_EQ_INT(ms_text_numbers("1,0x10", v, 8), -1);
    MS_CHECK_EQ_INT(ms_text_numbers("1,nan", v, 8), -1);
    /* an item of 300 characters is read whole, not cut at some buffer size */
    char big[400];
    snprintf(big, sizeof big, "1,2.%0300d3", 0);
    MS_CHECK_EQ_INT(ms_text_numbers(big, v, 8), 2);
    MS_CHECK_NEAR(v[1], 2.0, 1e-15);
    char longlist[2000] = "1";
    for (int i = 0; i < 200; i++)
        strcat(longlist, ",1.000000");
    MS_CHECK_EQ_INT(ms_text_numbers(longlist, v, 8), -1);
}

/* Control bytes are shown as \xNN; what does not fit ends in "...". */
static void test_visible(void)
{
    char buf[64];
    MS_CHECK(!strcmp(ms_text_visible("a\x1b[31mb\n", buf, sizeof buf), "a\\x1b[31mb\\x0a"));
    MS_CHECK(!strcmp(ms_text_visible("caf\xc3\xa9", buf, sizeof buf), "caf\xc3\xa9"));   /* UTF-8 kept */
    MS_CHECK(!strcmp(ms_text_visible("\xc2\x9b" "2J", buf, sizeof buf), "\\xc2\\x9b2J"));  /* C1 CSI */
    MS_CHECK(!strcmp(ms_text_visible("0123456789", buf, 8), "0123..."));
    MS_CHECK(!strcmp(ms_text_visible("", buf, sizeof buf), ""));
    MS_CHECK_EQ_INT(ms_text_has_control("plain caf\xc3\xa9 /x y"), 0);
    MS_CHECK_EQ_INT(ms_text_has_control("a\x1b[2J"), 1);
    MS_CHECK_EQ_INT(ms_text_has_control("tab\there"), 1);
    MS_CHECK_EQ_INT(ms_text_has_control("\xc2\x9b"), 1);
    MS_CHECK_EQ_INT(ms_text_has_control("x\x7f"), 1);
}

/* Keys seen: a repeat is found (with its first line), per section, case-folded
 * when asked, for any number of keys. */
static void test_keys(void)
{
    ms_text_keys k;
    ms_text_keys_init(&k, true);
    unsigned first = 0;
    MS_CHECK_EQ_INT(ms_text_keys_add(&k, "[A]", "LKY", 3, &first), 0);
    MS_CHECK_EQ_INT(ms_text_keys_add(&k, "[B]", "LKY", 4, &first), 0);
    MS_CHECK_EQ_INT(ms_text_keys_add(&k, "[A]", "lky", 9, &first), 1);
    MS_CHECK_EQ_INT(first, 3);
    char key[32];
    for (unsigned i = 0; i < 5000; i++) {
        snprintf(key, sizeof key, "K%u", i);
        MS_CHECK_EQ_INT(ms_text_keys_add(&k, "", key, 10 + i, &first), 0);
    }
    MS_CHECK_EQ_INT(ms_text_keys_add(&k, "", "k4321", 1, &first), 1);
    MS_CHECK_EQ_INT(first, 4331);
    ms_text_keys_free(&k);
    ms_text_keys_init(&k, false);
    MS_CHECK_EQ_INT(ms_text_keys_add(&k, "", "a", 1, NULL), 0);
    MS_CHECK_EQ_INT(ms_text_keys_add(&k, "", "A", 2, NULL), 0);
    MS_CHECK_EQ_INT(ms_text_keys_add(&k, "", "a", 3, NULL), 1);
    ms_text_keys_free(&k);
    ms_text_keys_free(&k);   /* twice is harmless */
}

static char dir[64];

static void write_file(const char *path, const char *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    MS_CHECK(f != NULL);
    if (!f)
        return;
    MS_CHECK(fwrite(data, 1, n, f) == n);
    fclose(f);
}

/* The file-input policy: only regular files are read, and without blocking; a
 * FIFO, a directory and a device are refused naming the path and the kind. */
static void test_read_not_regular(void)
{
    char fifo[128], err[512];
    snprintf(fifo, sizeof fifo, "%s/f.veh", dir);
    MS_CHECK(mkfifo(fifo, 0644) == 0);
    alarm(10);   /* a reader that blocks fails the test instead of hanging it */
    const char *const paths[] = {fifo, dir, "/dev/zero", "/dev/null"};
    const char *const kinds[] = {"a FIFO", "a directory", "a character device", "a character device"};
    for (size_t i = 0; i < 4; i++) {
        err[0] = '\0';
        char *t = ms_read_text_file(paths[i], err, sizeof err);
        MS_CHECK_MSG(t == NULL, "%s was read", paths[i]);
        free(t);
        MS_CHECK_MSG(strstr(err, paths[i]) && strstr(err, kinds[i]) && strstr(err, "not a regular file"),
                     "%s: '%s'", paths[i], err);
    }
    alarm(0);
    remove(fifo);
    MS_CHECK(ms_read_text_file("/nonexistent-ms/x", err, sizeof err) == NULL);
    MS_CHECK(strstr(err, "/nonexistent-ms/x") && strstr(err, "No such file"));
}

/* The size limit means what it says: exactly 4 MiB is read, one byte more is not. */
static void test_read_size_limit(void)
{
    char path[128], err[512];
    snprintf(path, sizeof path, "%s/big.txt", dir);
    char *data = malloc(MS_TEXT_MAX_BYTES + 1u);
    MS_CHECK(data != NULL);
    if (!data)
        return;
    for (size_t i = 0; i <= MS_TEXT_MAX_BYTES; i++)
        data[i] = (i % 64u == 63u) ? '\n' : 'x';
    write_file(path, data, MS_TEXT_MAX_BYTES);
    char *t = ms_read_text_file(path, err, sizeof err);
    MS_CHECK_MSG(t != NULL, "a file of exactly 4 MiB refused: %s", err);
    MS_CHECK(t && strlen(t) == MS_TEXT_MAX_BYTES);
    free(t);
    write_file(path, data, MS_TEXT_MAX_BYTES + 1u);
    t = ms_read_text_file(path, err, sizeof err);
    MS_CHECK(t == NULL);
    free(t);
    MS_CHECK_MSG(strstr(err, "4194305 bytes") && strstr(err, "at most 4194304"), "'%s'", err);
    free(data);
    write_file(path, "", 0);
    t = ms_read_text_file(path, err, sizeof err);
    MS_CHECK(t && t[0] == '\0');   /* an empty file is an empty text */
    free(t);
    remove(path);
}

/* Bytes checked: a NUL, an escape or a lone CR is refused with line and column,
 * TAB and CR LF are text. */
static void test_read_bytes(void)
{
    char path[128], err[512];
    snprintf(path, sizeof path, "%s/b.txt", dir);
#define C(lit) lit, sizeof(lit) - 1u
    static const struct {
        const char *data;
        size_t n;
        const char *expect;   /* NULL: accepted */
    } cases[] = {
        {C("a = 1\r\nb\t= 2\r\n"), NULL},
        {C("a = 1\nb = 2\0 # hidden = 3\n"), ":2:6: NUL byte"},
        {C("a = 1\nb = \x1b[2J\n"), ":2:5: control byte 0x1b"},
        {C("a = 1\rb = 2\n"), ":1:6: control byte 0x0d"},
        {C("x = \xc2\x9b" "31m\n"), ":1:5: C1 control character U+009B"},
        {C("x = \x7f\n"), "control byte 0x7f"},
        {C("name = caf\xc3\xa9\n"), NULL},
    };
#undef C
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        write_file(path, cases[i].data, cases[i].n);
        err[0] = '\0';
        char *t = ms_read_text_file(path, err, sizeof err);
        if (!cases[i].expect) {
            MS_CHECK_MSG(t != NULL, "case %zu refused: %s", i, err);
        } else {
            MS_CHECK_MSG(t == NULL, "case %zu accepted", i);
            MS_CHECK_MSG(strstr(err, cases[i].expect) != NULL, "case %zu: '%s' lacks '%s'", i, err,
                         cases[i].expect);
        }
        free(t);
    }
    remove(path);
    /* a path with an escape in it is shown escaped */
    char esc[160];
    snprintf(esc, sizeof esc, "%s/\x1b[31mred", dir);
    MS_CHECK(ms_read_text_file(esc, err, sizeof err) == NULL);
    MS_CHECK_MSG(strchr(err, '\x1b') == NULL && strstr(err, "\\x1b[31mred"), "'%s'", err);
}

int main(void)
{
    MS_RUN(test_lines);
    MS_RUN(test_long_line);
    MS_RUN(test_trim_and_key_value);
    MS_RUN(test_number);
    MS_RUN(test_uint);
    MS_RUN(test_numbers);
    MS_RUN(test_visible);
    MS_RUN(test_keys);
    snprintf(dir, sizeof dir, "/tmp/ms_textfile_XXXXXX");
    if (!mkdtemp(dir)) {
        printf("FAIL textfile_setup: mkdtemp failed\n");
        return 1;
    }
    MS_RUN(test_read_not_regular);
    MS_RUN(test_read_size_limit);
    MS_RUN(test_read_bytes);
    rmdir(dir);
    return ms_test_finish();
}
