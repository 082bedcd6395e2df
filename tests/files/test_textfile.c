/* test_textfile.c - sim/ms_textfile: the line parsing the parameter-file readers share. */
#include <string.h>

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

static void test_number(void)
{
    double v = 0;
    MS_CHECK_EQ_INT(ms_text_number("1.5", &v), 0);
    MS_CHECK_NEAR(v, 1.5, 0);
    MS_CHECK_EQ_INT(ms_text_number("-2e3  ", &v), 0);
    MS_CHECK_NEAR(v, -2000.0, 0);
    v = 7;
    MS_CHECK_EQ_INT(ms_text_number("", &v), -1);
    MS_CHECK_EQ_INT(ms_text_number("1.5x", &v), -1);
    MS_CHECK_EQ_INT(ms_text_number("1.5 2", &v), -1);
    MS_CHECK_EQ_INT(ms_text_number("1e999", &v), -1);
    MS_CHECK_NEAR(v, 7, 0);   /* untouched on failure */
}

int main(void)
{
    MS_RUN(test_lines);
    MS_RUN(test_long_line);
    MS_RUN(test_trim_and_key_value);
    MS_RUN(test_number);
    return ms_test_finish();
}
