/* test_fixed.c - ms_fixed against exact integer references and libm.
 *
 * Every function is swept over its whole input range (strided, plus dense
 * windows around the special points) and its worst error is printed as a
 * commentary line `metric <name>=<value>` (docs/steering.md quotes them).
 * The asserted bounds are the ones stated in core/steer/ms_fixed.h.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "fixed_ref.h"
#include "ms_fixed.h"
#include "ms_test.h"

#define Q29 536870912.0
#define Q16 65536.0
#define PI 3.14159265358979323846

static uint32_t rng_state = 12345u;
static uint32_t rnd(void)
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return rng_state = x;
}
static int32_t rnd_i32(void) { return (int32_t)rnd(); }

/* Exact clamp reference. */
static int32_t ref_clamp(int64_t v, int *sat)
{
    if (v > INT32_MAX) { *sat = 1; return INT32_MAX; }
    if (v < INT32_MIN) { *sat = 1; return INT32_MIN; }
    *sat = 0;
    return (int32_t)v;
}

/* round(p / 2^s), ties away from zero, with C division (a different
 * implementation from the shifts under test). */
static int64_t ref_round_div(int64_t p, int64_t d)
{
    int64_t q = p / d, r = p % d;
    int64_t ar = r < 0 ? -r : r;
    if (ar >= d - ar)
        q += p < 0 ? -1 : 1;
    return q;
}

static void test_add_sub_neg_abs(void)
{
    const int32_t edge[] = { 0, 1, -1, INT32_MAX, INT32_MIN, INT32_MAX - 1, INT32_MIN + 1, MS_Q29_ONE, -MS_Q29_ONE };
    for (int n = 0; n < 400000; n++) {
        int32_t a, b;
        if (n < 81) {
            a = edge[n / 9];
            b = edge[n % 9];
        } else {
            a = rnd_i32();
            b = rnd_i32();
        }
        int rs;
        bool sat = false;
        int32_t r = ms_add_sat(a, b, &sat);
        MS_CHECK_EQ_INT(r, ref_clamp((int64_t)a + b, &rs));
        MS_CHECK_EQ_INT(sat, rs);
        sat = false;
        r = ms_sub_sat(a, b, &sat);
        MS_CHECK_EQ_INT(r, ref_clamp((int64_t)a - b, &rs));
        MS_CHECK_EQ_INT(sat, rs);
        sat = false;
        r = ms_neg_sat(a, &sat);
        MS_CHECK_EQ_INT(r, ref_clamp(-(int64_t)a, &rs));
        MS_CHECK_EQ_INT(sat, rs);
        sat = false;
        r = ms_abs_sat(a, &sat);
        MS_CHECK_EQ_INT(r, ref_clamp(a < 0 ? -(int64_t)a : a, &rs));
        MS_CHECK_EQ_INT(sat, rs);
    }
    /* The flag is sticky: a later exact operation does not clear it. */
    bool sat = false;
    (void)ms_add_sat(INT32_MAX, 1, &sat);
    (void)ms_add_sat(1, 1, &sat);
    MS_CHECK(sat);
    /* NULL flag allowed. */
    MS_CHECK_EQ_INT(ms_add_sat(INT32_MAX, 1, NULL), INT32_MAX);
}

static void test_mul(void)
{
    for (int n = 0; n < 400000; n++) {
        int32_t a = rnd_i32(), b = rnd_i32();
        if (n & 1) /* also magnitudes around 1 where results are in range */
            b >>= (int)(rnd() % 24u);
        int rs;
        bool sat = false;
        int32_t r = ms_q29_mul_sat(a, b, &sat);
        MS_CHECK_EQ_INT(r, ref_clamp(ref_round_div((int64_t)a * b, (int64_t)1 << 29), &rs));
        MS_CHECK_EQ_INT(sat, rs);
        if (a != INT32_MIN && !rs) /* sign symmetry: (-a) b == -(a b) exactly */
            MS_CHECK_EQ_INT(ms_q29_mul_sat(-a, b, NULL), -(int64_t)r);
        sat = false;
        r = ms_q16_mul_sat(a, b, &sat);
        MS_CHECK_EQ_INT(r, ref_clamp(ref_round_div((int64_t)a * b, (int64_t)1 << 16), &rs));
        MS_CHECK_EQ_INT(sat, rs);
        sat = false;
        r = ms_q16_mul_q29_sat(a, b, &sat);
        MS_CHECK_EQ_INT(r, ref_clamp(ref_round_div((int64_t)a * b, (int64_t)1 << 29), &rs));
        MS_CHECK_EQ_INT(sat, rs);
    }
    MS_CHECK_EQ_INT(ms_q29_mul_sat(MS_Q29_ONE, 12345, NULL), 12345);
    MS_CHECK_EQ_INT(ms_q16_mul_sat(MS_Q16_ONE, -777, NULL), -777);
}

static void test_div(void)
{
    double worst = 0;
    for (int n = 0; n < 300000; n++) {
        int32_t a = rnd_i32(), b = rnd_i32();
        if (n % 3 == 1)
            b >>= (int)(rnd() % 31u);
        if (n % 3 == 2)
            a >>= (int)(rnd() % 31u);
        for (int fmt = 0; fmt < 2; fmt++) {
            int32_t q;
            ms_fx_status st = fmt ? ms_q16_div(a, b, &q) : ms_q29_div(a, b, &q);
            double scale = fmt ? Q16 : Q29;
            if (b == 0) {
                MS_CHECK_EQ_INT(st, MS_FX_DIV_ZERO);
                continue;
            }
            double exact = (double)a / (double)b * scale;
            if (exact >= 2147483647.5 || exact < -2147483648.5) {
                MS_CHECK_EQ_INT(st, MS_FX_SATURATED);
                MS_CHECK_EQ_INT(q, exact > 0 ? INT32_MAX : INT32_MIN);
            } else if (fabs(exact) < 2147483600.0) {
                MS_CHECK_EQ_INT(st, MS_FX_OK);
                double e = fabs((double)q - exact);
                if (e > worst)
                    worst = e;
                MS_CHECK_MSG(e <= 0.5 + 1e-6, "div %d/%d fmt %d: %d vs %.3f", a, b, fmt, q, exact);
            }
        }
    }
    int32_t q = 7;
    MS_CHECK_EQ_INT(ms_q29_div(5, 0, &q), MS_FX_DIV_ZERO);
    MS_CHECK_EQ_INT(q, INT32_MAX);
    MS_CHECK_EQ_INT(ms_q29_div(-5, 0, &q), MS_FX_DIV_ZERO);
    MS_CHECK_EQ_INT(q, INT32_MIN);
    MS_CHECK_EQ_INT(ms_q29_div(MS_Q29_ONE, 2 * MS_Q29_ONE, &q), MS_FX_OK);
    MS_CHECK_EQ_INT(q, MS_Q29_ONE / 2);
    printf("metric div_max_err_lsb=%.4f\n", worst);
}

static void test_rshift_round(void)
{
    for (int n = 0; n < 200000; n++) {
        int64_t v = (int64_t)(((uint64_t)rnd() << 32) | rnd()) >> (rnd() % 40u);
        unsigned s = 1u + rnd() % 62u;
        MS_CHECK_EQ_INT(ms_rshift_round64(v, s), ref_round_div(v, (int64_t)1 << s));
    }
    MS_CHECK_EQ_INT(ms_rshift_round64(-3, 1), -2); /* -1.5 -> -2, ties away from zero */
    MS_CHECK_EQ_INT(ms_rshift_round64(3, 1), 2);
    MS_CHECK_EQ_INT(ms_rshift_round64(-5, 0), -5);
}

static void test_conversions(void)
{
    double worst = 0;
    for (int32_t m = -229183; m <= 229183; m++) {
        bool sat = false;
        ms_q29_t q = ms_q29_from_mdeg(m, &sat);
        double exact = m * PI / 180000.0 * Q29;
        if (exact < 2147483647.5) {
            double e = fabs(q - exact);
            if (e > worst)
                worst = e;
            MS_CHECK_MSG(e <= 0.5 + 1e-3, "from_mdeg(%d) = %d, exact %.3f", m, q, exact);
            MS_CHECK(!sat);
            MS_CHECK_EQ_INT(ms_q29_to_mdeg(q), m);  /* round trip (LSB << 1 mdeg) */
        } else {
            MS_CHECK(sat);
        }
        if ((m & 1023) == 0 && m > -200000 && m < 200000)
            MS_CHECK_EQ_INT(MS_Q29_MDEG(m), q);  /* the table macro agrees bit for bit */
    }
    bool sat = false;
    MS_CHECK_EQ_INT(ms_q29_from_mdeg(300000, &sat), MS_Q29_MAX);
    MS_CHECK(sat);
    sat = false;
    MS_CHECK_EQ_INT(ms_q29_from_mdeg(INT32_MIN, &sat), MS_Q29_MIN);
    MS_CHECK(sat);
    printf("metric q29_from_mdeg_max_err_lsb=%.4f\n", worst);

    double wm = 0, wu = 0;
    for (int n = 0; n < 300000; n++) {
        ms_q29_t q = rnd_i32();
        double deg = q / Q29 * 180.0 / PI;
        double em = fabs(ms_q29_to_mdeg(q) - deg * 1e3), eu = fabs(ms_q29_to_udeg(q) - deg * 1e6);
        if (em > wm) wm = em;
        if (eu > wu) wu = eu;
    }
    MS_CHECK_MSG(wm <= 0.5 + 1e-6, "to_mdeg worst %.6f", wm);
    MS_CHECK_MSG(wu <= 0.5 + 1e-3, "to_udeg worst %.6f", wu);
    printf("metric q29_to_mdeg_max_err=%.6f\nmetric q29_to_udeg_max_err=%.6f\n", wm, wu);

    for (int n = 0; n < 300000; n++) {
        int32_t milli = rnd_i32() >> (rnd() % 31u);
        bool s2 = false;
        ms_q16_t q = ms_q16_from_milli(milli, &s2);
        double exact = milli / 1000.0 * Q16;
        if (fabs(exact) < 2147483000.0) {
            MS_CHECK(!s2);
            MS_CHECK_MSG(fabs(q - exact) <= 0.5 + 1e-6, "from_milli(%d)=%d", milli, q);
            MS_CHECK_EQ_INT(ms_q16_to_milli(q), milli);  /* LSB 0.015 milli: exact round trip */
        } else if (fabs(exact) > 2147484000.0) {
            MS_CHECK(s2);
        }
        ms_q16_t x = rnd_i32();
        MS_CHECK(fabs(ms_q16_to_milli(x) - x / Q16 * 1000.0) <= 0.5 + 1e-6);
        MS_CHECK_EQ_INT(ms_q29_to_q16(x), ref_round_div(x, 8192));
        bool s3 = false;
        ms_q29_t y = ms_q16_to_q29(x, &s3);
        int rs;
        MS_CHECK_EQ_INT(y, ref_clamp((int64_t)x * 8192, &rs));
        MS_CHECK_EQ_INT(s3, rs);
    }
    MS_CHECK_EQ_INT(MS_Q16_KMH_MILLI(36000), 10 * MS_Q16_ONE);
    MS_CHECK_EQ_INT(MS_Q16_MILLI(-1500), -(MS_Q16_ONE + MS_Q16_ONE / 2));
}

/* Inputs for the sweeps: the whole int32 range by a stride, plus dense
 * windows around the multiples of pi/4 (where range reduction switches). */
#define SWEEP_STRIDE 1777u

static void test_sincos(void)
{
    double ws = 0, wc = 0;
    uint64_t n = 0;
    for (int64_t q = INT32_MIN; q <= INT32_MAX; q += SWEEP_STRIDE, n++) {
        ms_q29_t x = (ms_q29_t)q, s, c;
        ms_fx_sincos(x, &s, &c);
        double xr = x / Q29;
        double es = fabs(s - sin(xr) * Q29), ec = fabs(c - cos(xr) * Q29);
        if (es > ws) ws = es;
        if (ec > wc) wc = ec;
    }
    for (int k = -5; k <= 5; k++) {
        int64_t c0 = (int64_t)llround(k * PI / 4 * Q29);
        for (int64_t q = c0 - 20000; q <= c0 + 20000; q++) {
            if (q < INT32_MIN || q > INT32_MAX)
                continue;
            ms_q29_t s, c;
            ms_fx_sincos((ms_q29_t)q, &s, &c);
            double xr = (double)q / Q29;
            double es = fabs(s - sin(xr) * Q29), ec = fabs(c - cos(xr) * Q29);
            if (es > ws) ws = es;
            if (ec > wc) wc = ec;
        }
    }
    MS_CHECK_MSG(ws <= 1.0, "sin worst %.3f LSB", ws);
    MS_CHECK_MSG(wc <= 1.0, "cos worst %.3f LSB", wc);
    MS_CHECK_EQ_INT(ms_fx_sin(0), 0);
    MS_CHECK_EQ_INT(ms_fx_cos(0), MS_Q29_ONE);
    printf("metric sin_max_err_lsb=%.4f\nmetric cos_max_err_lsb=%.4f\nmetric sincos_points=%llu\n",
           ws, wc, (unsigned long long)n);
}

static void test_tan(void)
{
    double worst_rel = 0, worst_deg60 = 0;
    for (int64_t q = INT32_MIN; q <= INT32_MAX; q += SWEEP_STRIDE) {
        ms_q29_t x = (ms_q29_t)q, t;
        ms_fx_status st = ms_fx_tan(x, &t);
        double xr = x / Q29, ex = tan(xr);
        if (fabs(ex) < 3.9999) {
            MS_CHECK_MSG(st == MS_FX_OK, "tan(%.6f) status %d", xr, st);
            /* Bound: 1 LSB + relative 2^-29 of the quotient, scaled by the
             * condition number of tan (1 + tan^2) for the 1-LSB sin/cos errors. */
            double e = fabs(t - ex * Q29);
            double bound = 1.0 + 2.0 * (1.0 + ex * ex);
            MS_CHECK_MSG(e <= bound, "tan(%.9f) = %d, exact %.2f (err %.2f LSB)", xr, t, ex * Q29, e);
            double rel = e / (1.0 + ex * ex);
            if (rel > worst_rel) worst_rel = rel;
            if (fabs(xr) <= 60.0 * PI / 180.0) {
                /* As a wheel angle: the error of atan(tan_fx) in degrees. */
                double dd = fabs(atan(t / Q29) - xr) * 180.0 / PI;
                if (dd > worst_deg60) worst_deg60 = dd;
            }
        } else if (fabs(ex) > 4.0001) {
            MS_CHECK_MSG(st == MS_FX_SATURATED, "tan(%.6f) = %.3f should saturate", xr, ex);
            MS_CHECK(t == (ex > 0 ? MS_Q29_MAX : MS_Q29_MIN));
        }
    }
    MS_CHECK(worst_deg60 <= 0.005);
    printf("metric tan_max_err_lsb_over_1_plus_tan2=%.4f\nmetric tan_angle_err_deg_within_60=%.3g\n",
           worst_rel, worst_deg60);
}

static void test_atan(void)
{
    double w29 = 0, w16 = 0, w2 = 0;
    for (int64_t q = INT32_MIN; q <= INT32_MAX; q += SWEEP_STRIDE) {
        ms_q29_t t = (ms_q29_t)q;
        double e = fabs(ms_fx_atan(t) - atan(t / Q29) * Q29);
        if (e > w29) w29 = e;
        double e2 = fabs(ms_fx_atan_q16(t) - atan(t / Q16) * Q29);
        if (e2 > w16) w16 = e2;
        if (t != INT32_MIN) /* odd symmetry, exactly */
            MS_CHECK_EQ_INT(ms_fx_atan(-t), -(int64_t)ms_fx_atan(t));
    }
    for (int32_t t = -300000; t <= 300000; t++) { /* dense around 0 */
        double e = fabs(ms_fx_atan(t) - atan(t / Q29) * Q29);
        if (e > w29) w29 = e;
    }
    /* atan2 over random pairs of every magnitude, 32-bit and 64-bit. */
    for (int n = 0; n < 400000; n++) {
        int32_t y = rnd_i32() >> (rnd() % 31u), x = rnd_i32() >> (rnd() % 31u);
        double e = fabs(ms_fx_atan2(y, x) - atan2((double)y, (double)x) * Q29);
        if (e > w2) w2 = e;
        int64_t y6 = (int64_t)y * (1 << 30) + (int32_t)rnd(), x6 = (int64_t)x * (1 << 30) + (int32_t)rnd();
        double e6 = fabs(ms_fx_atan2_i64(y6, x6) - atan2((double)y6, (double)x6) * Q29);
        if (e6 > w2) w2 = e6;
    }
    MS_CHECK_EQ_INT(ms_fx_atan2(0, 0), 0);
    MS_CHECK_EQ_INT(ms_fx_atan2(0, -5), MS_Q29_PI);
    MS_CHECK_EQ_INT(ms_fx_atan2(7, 0), MS_Q29_PI_2);
    MS_CHECK_EQ_INT(ms_fx_atan2(-7, 0), -MS_Q29_PI_2);
    MS_CHECK_EQ_INT(ms_fx_atan2(INT32_MIN, INT32_MIN), ms_fx_atan2(-1, -1));
    /* Extreme 64-bit inputs are clamped, not undefined. */
    MS_CHECK(abs(ms_fx_atan2_i64(INT64_MIN, 1) + MS_Q29_PI_2) <= 1);
    MS_CHECK(abs(ms_fx_atan2_i64(INT64_MIN, INT64_MIN) + 3 * (MS_Q29_PI / 4)) <= 2);
    MS_CHECK_MSG(w29 <= 1.0, "atan worst %.3f LSB", w29);
    MS_CHECK_MSG(w16 <= 1.0, "atan_q16 worst %.3f LSB", w16);
    MS_CHECK_MSG(w2 <= 1.0, "atan2 worst %.3f LSB", w2);
    printf("metric atan_max_err_lsb=%.4f\nmetric atan_q16_max_err_lsb=%.4f\nmetric atan2_max_err_lsb=%.4f\n",
           w29, w16, w2);
}

/* The unrolled CORDIC, the clz normalisation and the 64/32 long division
 * (issue 15: one steering step under 6 000 Cortex-M3 instructions) must give
 * exactly what the previous code gave: the golden vectors depend on it. */
static int32_t rnd_any_magnitude(void) { return rnd_i32() >> (rnd() % 32u); }

static void test_bitexact_sincos(void)
{
    unsigned diff = 0;
    for (int64_t q = INT32_MIN; q <= INT32_MAX; q += 1021) {   /* strided sweep of every angle */
        const int32_t x = (int32_t)q;
        int32_t s, c, rs, rc;
        ms_fx_sincos(x, &s, &c);
        ref_sincos(x, &rs, &rc);
        if (s != rs || c != rc)
            MS_CHECK_MSG(diff++ > 0, "sincos(%d): %d %d, reference %d %d", x, s, c, rs, rc);
    }
    for (int n = 0; n < 300000; n++) {
        const int32_t x = n < 100000 ? n - 50000 : rnd_any_magnitude();
        int32_t s, c, rs, rc;
        ms_fx_sincos(x, &s, &c);
        ref_sincos(x, &rs, &rc);
        if (s != rs || c != rc)
            MS_CHECK_MSG(diff++ > 0, "sincos(%d): %d %d, reference %d %d", x, s, c, rs, rc);
    }
    MS_CHECK_EQ_INT(diff, 0);
}

static void test_bitexact_atan2(void)
{
    unsigned diff = 0;
    const int64_t edge[] = { 0, 1, -1, 2, INT64_MAX, INT64_MIN, INT64_MIN + 1, (int64_t)1 << 62,
                             -((int64_t)1 << 62), ((int64_t)1 << 57) - 1, (int64_t)1 << 57,
                             (int64_t)1 << 58, ((int64_t)1 << 58) - 1, (int64_t)1 << 50,
                             ((int64_t)1 << 50) - 1, INT32_MAX, INT32_MIN, 255, 256 };
    const int ne = (int)(sizeof edge / sizeof edge[0]);
    for (int i = 0; i < ne * ne; i++) {
        const int64_t y = edge[i / ne], x = edge[i % ne];
        const int32_t a = ms_fx_atan2_i64(y, x), r = ref_atan2_i64(y, x);
        if (a != r)
            MS_CHECK_MSG(diff++ > 0, "atan2(%lld, %lld): %d, reference %d", (long long)y,
                         (long long)x, a, r);
    }
    for (int n = 0; n < 400000; n++) {
        /* Every magnitude from 1 to 2^63, both signs, both orders. */
        const unsigned sy = rnd() % 64u, sx = n % 4 == 0 ? sy : rnd() % 64u;
        const int64_t y = (int64_t)(((uint64_t)rnd() << 32 | rnd()) >> sy);
        const int64_t x = (int64_t)(((uint64_t)rnd() << 32 | rnd()) >> sx);
        const int32_t a = ms_fx_atan2_i64(y, x), r = ref_atan2_i64(y, x);
        if (a != r)
            MS_CHECK_MSG(diff++ > 0, "atan2(%lld, %lld): %d, reference %d", (long long)y,
                         (long long)x, a, r);
        const int32_t y32 = rnd_any_magnitude(), x32 = rnd_any_magnitude();
        if (ms_fx_atan2(y32, x32) != ref_atan2_i64(y32, x32))
            MS_CHECK_MSG(diff++ > 0, "atan2(%d, %d) differs", y32, x32);
    }
    MS_CHECK_EQ_INT(diff, 0);
}

static void test_bitexact_div(void)
{
    unsigned diff = 0;
    const int32_t edge[] = { 0, 1, -1, 2, -2, 3, INT32_MAX, INT32_MIN, INT32_MAX - 1, INT32_MIN + 1,
                             MS_Q29_ONE, -MS_Q29_ONE, MS_Q16_ONE, 65535, 65537, 1 << 30, 7, 46341 };
    const int ne = (int)(sizeof edge / sizeof edge[0]);
    for (int n = 0; n < 2000000; n++) {
        int32_t a, b;
        if (n < ne * ne) {
            a = edge[n / ne];
            b = edge[n % ne];
        } else {
            a = rnd_any_magnitude();
            b = rnd_any_magnitude();
        }
        for (unsigned frac = 16u; frac <= 29u; frac += 13u) {
            int32_t q = 0, rq = 0;
            const ms_fx_status st = frac == 29u ? ms_q29_div(a, b, &q) : ms_q16_div(a, b, &q);
            const int rst = ref_div_q(a, b, frac, &rq);
            if (q != rq || (int)st != rst)
                MS_CHECK_MSG(diff++ > 0, "div(%d, %d) Q%u: %d status %d, reference %d status %d",
                             a, b, frac, q, (int)st, rq, rst);
        }
    }
    MS_CHECK_EQ_INT(diff, 0);
}

int main(void)
{
    MS_RUN(test_add_sub_neg_abs);
    MS_RUN(test_mul);
    MS_RUN(test_div);
    MS_RUN(test_rshift_round);
    MS_RUN(test_conversions);
    MS_RUN(test_sincos);
    MS_RUN(test_tan);
    MS_RUN(test_atan);
    MS_RUN(test_bitexact_sincos);
    MS_RUN(test_bitexact_atan2);
    MS_RUN(test_bitexact_div);
    return ms_test_finish();
}
