/* ms_test.h - the project's minimal test runner (header only, no dependency).
 *
 * A test binary defines test functions and calls ms_test_run() for each, then
 * returns ms_test_finish().  Output follows tests/run_tests.sh's protocol:
 * "PASS name", "FAIL name: why", "SKIPPED name: why", one line per test.
 * Checks record the first failure of a test with file and line; a test keeps
 * running after a failed check so one run shows every broken property.
 */
#ifndef MS_TEST_H
#define MS_TEST_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    const char *name;   /* current test */
    int failed;         /* checks failed in the current test */
    int skipped;        /* the current test called ms_test_skip() */
    char why[512];      /* first failure or skip reason */
    int n_pass, n_fail, n_skip;
} ms_test_state;

static ms_test_state ms_t;  /* test-side only: the runner's own state */

static inline void ms_test_failf(const char *file, int line, const char *fmt, ...)
{
    if (ms_t.failed++ == 0) {
        int n = snprintf(ms_t.why, sizeof ms_t.why, "%s:%d: ", file, line);
        va_list ap;
        va_start(ap, fmt);
        if (n > 0 && (size_t)n < sizeof ms_t.why)
            vsnprintf(ms_t.why + n, sizeof ms_t.why - (size_t)n, fmt, ap);
        va_end(ap);
    }
}

/* Mark the current test skipped with a reason (counted as skipped, never passed). */
static inline void ms_test_skip(const char *why)
{
    ms_t.skipped = 1;
    snprintf(ms_t.why, sizeof ms_t.why, "%s", why);
}

/* Run one test function and print its result line. */
static inline void ms_test_run(const char *name, void (*fn)(void))
{
    ms_t.name = name;
    ms_t.failed = 0;
    ms_t.skipped = 0;
    ms_t.why[0] = '\0';
    fn();
    if (ms_t.failed) {
        printf("FAIL %s: %s (%d failed checks)\n", name, ms_t.why, ms_t.failed);
        ms_t.n_fail++;
    } else if (ms_t.skipped) {
        printf("SKIPPED %s: %s\n", name, ms_t.why);
        ms_t.n_skip++;
    } else {
        printf("PASS %s\n", name);
        ms_t.n_pass++;
    }
    fflush(stdout);
}

/* Exit status for main(): non-zero when any test failed. */
static inline int ms_test_finish(void) { return ms_t.n_fail ? 1 : 0; }

/* Checks need the caller's file and line, hence macros. */
#define MS_CHECK(cond) \
    do { if (!(cond)) ms_test_failf(__FILE__, __LINE__, "check failed: %s", #cond); } while (0)
#define MS_CHECK_MSG(cond, ...) \
    do { if (!(cond)) ms_test_failf(__FILE__, __LINE__, __VA_ARGS__); } while (0)
#define MS_CHECK_EQ_INT(a, b) \
    do { long long ms_a_ = (long long)(a), ms_b_ = (long long)(b); \
         if (ms_a_ != ms_b_) ms_test_failf(__FILE__, __LINE__, "%s == %lld, expected %s == %lld", \
                                           #a, ms_a_, #b, ms_b_); } while (0)
#define MS_CHECK_NEAR(a, b, tol) \
    do { double ms_a_ = (double)(a), ms_b_ = (double)(b), ms_t_ = (double)(tol); \
         if (!(fabs(ms_a_ - ms_b_) <= ms_t_)) ms_test_failf(__FILE__, __LINE__, \
             "%s = %.9g, expected %.9g +- %.3g", #a, ms_a_, ms_b_, ms_t_); } while (0)

#define MS_RUN(fn) ms_test_run(#fn, fn)

#endif
