/* steer_testlib.h - helpers shared by the steering core's host tests and
 * benchmark: a seeded PRNG, random valid configurations, unit conversions. */
#ifndef STEER_TESTLIB_H
#define STEER_TESTLIB_H

#include <math.h>
#include <stdint.h>

#include "ms_steer.h"

#define TL_Q29 536870912.0
#define TL_Q16 65536.0
#define TL_PI 3.14159265358979323846

typedef struct { uint32_t s; } tl_rng;

static inline uint32_t tl_next(tl_rng *r)
{
    uint32_t x = r->s ? r->s : 0x9E3779B9u;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return r->s = x;
}
/* Uniform integer in [lo, hi]. */
static inline int32_t tl_range(tl_rng *r, int32_t lo, int32_t hi)
{
    return lo + (int32_t)(tl_next(r) % (uint32_t)(hi - lo + 1));
}
static inline double tl_deg(ms_q29_t x) { return x / TL_Q29 * 180.0 / TL_PI; }
static inline double tl_rad(ms_q29_t x) { return x / TL_Q29; }
static inline ms_q29_t tl_q29_rad(double rad) { return (ms_q29_t)llround(rad * TL_Q29); }
static inline ms_q29_t tl_q29_deg(double deg) { return tl_q29_rad(deg * TL_PI / 180.0); }
static inline ms_q16_t tl_q16(double v) { return (ms_q16_t)llround(v * TL_Q16); }
static inline ms_q16_t tl_kmh(double kmh) { return tl_q16(kmh / 3.6); }

/* A random valid configuration: 1..6 axles, front axles positive, rear
 * (behind the middle) counter-steering and low-speed-only, maxima up to
 * max_deg.  symmetric: left and right wheels get the same limits (needed for
 * exact mirror symmetry). */
static inline void tl_random_cfg(tl_rng *r, ms_steer_cfg *c, int symmetric, int max_deg)
{
    *c = (ms_steer_cfg){ 0 };
    c->n_axles = (uint8_t)tl_range(r, 1, MS_MAX_AXLES);
    int32_t x = tl_range(r, 1000, 4000);
    int any = 0;
    for (unsigned a = 0; a < c->n_axles; a++) {
        ms_axle_cfg *ax = &c->axle[a];
        ax->x_mm = x;
        x -= tl_range(r, 800, 2500);
        ax->track_mm = tl_range(r, 1500, 3000);
        ax->steered = (tl_next(r) % 5u) != 0 || (a + 1 == c->n_axles && !any);
        int rear = c->n_axles > 1 && 2 * a >= c->n_axles;
        ax->low_speed_only = rear && (tl_next(r) % 4u) != 0;
        if (!ax->steered)
            continue;
        any = 1;
        int32_t in_md = tl_range(r, 2000, max_deg * 1000);
        int32_t out_md = tl_range(r, 500, in_md);
        int sign = rear ? -1 : 1;
        ax->max_inner_rad = MS_Q29_MDEG(sign * in_md);
        ax->max_outer_rad = MS_Q29_MDEG(sign * out_md);
        int32_t mech_md = in_md + tl_range(r, 0, 5000);
        if (mech_md > 90000)
            mech_md = 90000;
        int32_t slew_mdps = tl_range(r, 5000, 120000);
        for (int w = 0; w < 2; w++) {
            if (w == 1 && !symmetric) {
                mech_md = in_md + tl_range(r, 0, 5000);
                if (mech_md > 90000)
                    mech_md = 90000;
                slew_mdps = tl_range(r, 5000, 120000);
            }
            ax->wheel[w].mech_limit_rad = MS_Q29_MDEG(mech_md);
            ax->wheel[w].slew_limit_radps = (ms_q16_t)((MS_Q29_MDEG(slew_mdps) + 4096) / 8192);
        }
    }
}

/* A random valid steering strategy on top of *p (the other fields kept): fade
 * (random speeds), counter- to in-phase (random speeds and gain) or locked,
 * each with a random hysteresis.  Speeds within 0..110 km/h. */
static inline void tl_random_strategy(tl_rng *r, ms_steer_params *p)
{
    const int kind = tl_range(r, 0, 2);
    const int32_t s1 = tl_range(r, 0, 40000), s2 = s1 + tl_range(r, 500, 30000);
    p->aws_strategy = (ms_aws_strategy)kind;
    p->aws_fade_start_mps = MS_Q16_KMH_MILLI(s1);
    p->aws_fade_end_mps = MS_Q16_KMH_MILLI(s2);
    p->aws_hysteresis_mps = MS_Q16_KMH_MILLI(tl_range(r, 0, s1 < 5000 ? s1 : 5000));
    if (kind == MS_AWS_PHASE) {
        const int32_t s3 = s2 + tl_range(r, 0, 10000), s4 = s3 + tl_range(r, 500, 30000);
        p->aws_inphase_start_mps = MS_Q16_KMH_MILLI(s3);
        p->aws_inphase_end_mps = MS_Q16_KMH_MILLI(s4);
        p->aws_inphase_gain = (ms_q29_t)((int64_t)MS_Q29_ONE * tl_range(r, 1, 1000) / 1000);
    } else {
        p->aws_inphase_start_mps = p->aws_inphase_end_mps = 0;
        p->aws_inphase_gain = 0;
    }
}

/* The strategy's authority curve in double precision at v (m/s) with every
 * threshold lowered by shift (m/s): the reference the core is checked against. */
static inline double tl_schedule(const ms_steer_params *p, double v, double shift)
{
    if (p->aws_strategy == MS_AWS_LOCKED)
        return 0.0;
    const double f1 = p->aws_fade_start_mps / TL_Q16 - shift, f2 = p->aws_fade_end_mps / TL_Q16 - shift;
    if (p->aws_strategy == MS_AWS_PHASE) {
        const double i1 = p->aws_inphase_start_mps / TL_Q16 - shift, i2 = p->aws_inphase_end_mps / TL_Q16 - shift;
        const double g = p->aws_inphase_gain / TL_Q29;
        if (v > i1)
            return v >= i2 ? -g : -g * (v - i1) / (i2 - i1);
    }
    return v <= f1 ? 1.0 : v >= f2 ? 0.0 : (f2 - v) / (f2 - f1);
}

/* The steepest slope of the strategy's curve, |da/dv| in 1/(m/s) (0 when locked). */
static inline double tl_schedule_slope(const ms_steer_params *p)
{
    if (p->aws_strategy == MS_AWS_LOCKED)
        return 0.0;
    double s = 1.0 / ((p->aws_fade_end_mps - p->aws_fade_start_mps) / TL_Q16);
    if (p->aws_strategy == MS_AWS_PHASE) {
        const double g = p->aws_inphase_gain / TL_Q29;
        const double si = g / ((p->aws_inphase_end_mps - p->aws_inphase_start_mps) / TL_Q16);
        if (si > s)
            s = si;
    }
    return s;
}

#endif
