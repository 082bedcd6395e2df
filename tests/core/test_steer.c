/* test_steer.c - the steering core: mappings, Ackermann geometry, mirror
 * symmetry, AWS blend and hysteresis, supervision, limits (property test). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_steer.h"
#include "ms_test.h"
#include "steer_testlib.h"

/* A fresh, valid input at time now. */
static ms_steer_input input(ms_demand_kind kind, ms_q29_t demand, double kmh, ms_mapping map, uint32_t now)
{
    ms_steer_input in;
    memset(&in, 0, sizeof in);
    in.demand_kind = kind;
    in.demand = demand;
    in.demand_time_us = now;
    in.speed_valid = true;
    in.speed_mps = tl_kmh(kmh);
    in.speed_time_us = now;
    in.mapping = map;
    return in;
}

/* Params whose slew limits never bind for these configs: every step's
 * output is the target itself (the mapping under test). */
static ms_steer_cfg fast_cfg(const ms_steer_cfg *c)
{
    ms_steer_cfg f = *c;
    for (unsigned a = 0; a < f.n_axles; a++)
        for (int w = 0; w < 2; w++)
            f.axle[a].wheel[w].slew_limit_radps = tl_q16(1000.0);  /* 10 rad per 10 ms step */
    return f;
}

/* One step with a fresh input; returns the status. */
static uint32_t step_at(ms_steer *s, ms_steer_input in, uint32_t now, ms_steer_output *o)
{
    in.demand_time_us = now;
    in.speed_time_us = now;
    return ms_steer_step(s, &in, now, o);
}

static void test_init_and_params(void)
{
    ms_steer s;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &ms_cfg_original, &ms_steer_params_default), MS_STEER_OK);
    const char *field = NULL;
    MS_CHECK_EQ_INT(ms_steer_params_validate(&ms_steer_params_default, &field), MS_STEER_OK);
    /* Defaults as documented: 10 ms, 50 ms timeouts, 20 -> 40 km/h, 3 km/h, 120 km/h. */
    MS_CHECK_EQ_INT(ms_steer_params_default.step_us, 10000);
    MS_CHECK_EQ_INT(ms_steer_params_default.demand_timeout_us % ms_steer_params_default.step_us, 0);
    MS_CHECK_EQ_INT(ms_steer_params_default.speed_timeout_us % ms_steer_params_default.step_us, 0);
    MS_CHECK_NEAR(ms_steer_params_default.aws_fade_start_mps / TL_Q16 * 3.6, 20.0, 1e-3);
    MS_CHECK_NEAR(ms_steer_params_default.aws_fade_end_mps / TL_Q16 * 3.6, 40.0, 1e-3);
    MS_CHECK_NEAR(ms_steer_params_default.aws_hysteresis_mps / TL_Q16 * 3.6, 3.0, 1e-3);
    MS_CHECK_NEAR(ms_steer_params_default.speed_max_mps / TL_Q16 * 3.6, 120.0, 1e-3);

    struct { const char *field; void (*dummy)(void); } unused = { 0, 0 };
    (void)unused;
    ms_steer_params p;
#define BAD_PARAM(stmt, name) do { \
        p = ms_steer_params_default; stmt; field = NULL; \
        MS_CHECK_EQ_INT(ms_steer_params_validate(&p, &field), MS_STEER_E_PARAMS); \
        MS_CHECK_MSG(field && strcmp(field, name) == 0, "expected field %s, got %s", name, field ? field : "-"); \
        MS_CHECK_EQ_INT(ms_steer_init(&s, &ms_cfg_original, &p), MS_STEER_E_PARAMS); } while (0)
    BAD_PARAM(p.step_us = 0, "step_us");
    BAD_PARAM(p.step_us = 1000001, "step_us");
    BAD_PARAM(p.demand_timeout_us = p.step_us - 1, "demand_timeout_us");
    BAD_PARAM(p.demand_timeout_us = 0x80000000u, "demand_timeout_us");
    BAD_PARAM(p.speed_timeout_us = 0, "speed_timeout_us");
    BAD_PARAM(p.speed_max_mps = 0, "speed_max_mps");
    BAD_PARAM(p.aws_hysteresis_mps = -1, "aws_hysteresis_mps");
    BAD_PARAM(p.aws_hysteresis_mps = p.aws_fade_start_mps + 1, "aws_hysteresis_mps");
    BAD_PARAM(p.aws_fade_end_mps = p.aws_fade_start_mps, "aws_fade_end_mps");
    BAD_PARAM(p.aws_strategy = (ms_aws_strategy)3, "aws_strategy");
    /* counter- to in-phase: the in-phase ramp after the fade, a gain in (0, 1] */
#define PHASE_OK (p.aws_strategy = MS_AWS_PHASE, p.aws_inphase_start_mps = p.aws_fade_end_mps, \
                  p.aws_inphase_end_mps = tl_kmh(60), p.aws_inphase_gain = MS_Q29_ONE / 4)
    BAD_PARAM((PHASE_OK, p.aws_inphase_start_mps = p.aws_fade_end_mps - 1), "aws_inphase_start_mps");
    BAD_PARAM((PHASE_OK, p.aws_inphase_end_mps = p.aws_inphase_start_mps), "aws_inphase_end_mps");
    BAD_PARAM((PHASE_OK, p.aws_inphase_gain = 0), "aws_inphase_gain");
    BAD_PARAM((PHASE_OK, p.aws_inphase_gain = -1), "aws_inphase_gain");
    BAD_PARAM((PHASE_OK, p.aws_inphase_gain = MS_Q29_ONE + 1), "aws_inphase_gain");
    p = ms_steer_params_default;
    PHASE_OK;
    MS_CHECK_EQ_INT(ms_steer_params_validate(&p, &field), MS_STEER_OK);
    p.aws_inphase_gain = MS_Q29_ONE;   /* the limits themselves are allowed */
    MS_CHECK_EQ_INT(ms_steer_params_validate(&p, &field), MS_STEER_OK);
    /* the in-phase fields are not read by the other strategies */
    p.aws_strategy = MS_AWS_LOCKED;
    p.aws_inphase_gain = -5;
    MS_CHECK_EQ_INT(ms_steer_params_validate(&p, &field), MS_STEER_OK);
#undef PHASE_OK
#undef BAD_PARAM
    /* the default is today's fade with a zero in-phase tail */
    MS_CHECK_EQ_INT(ms_steer_params_default.aws_strategy, MS_AWS_FADE);
    MS_CHECK_EQ_INT(ms_steer_params_default.aws_inphase_start_mps, 0);
    MS_CHECK_EQ_INT(ms_steer_params_default.aws_inphase_end_mps, 0);
    MS_CHECK_EQ_INT(ms_steer_params_default.aws_inphase_gain, 0);
    MS_CHECK_EQ_INT(ms_steer_params_validate(NULL, &field), MS_STEER_E_PARAMS);

    /* A bad configuration, and a failed init leaves the state untouched. */
    ms_steer before;
    memset(&before, 0xA5, sizeof before);
    ms_steer t = before;
    ms_steer_cfg c = ms_cfg_original;
    c.axle[0].track_mm = 0;
    MS_CHECK_EQ_INT(ms_steer_init(&t, &c, &ms_steer_params_default), MS_STEER_E_CONFIG);
    MS_CHECK(memcmp(&t, &before, sizeof t) == 0);
    MS_CHECK_EQ_INT(ms_steer_init(&t, NULL, &ms_steer_params_default), MS_STEER_E_CONFIG);
    MS_CHECK_EQ_INT(ms_steer_init(NULL, &ms_cfg_original, &ms_steer_params_default), MS_STEER_E_CONFIG);
    /* A slew limit below one LSB per step: the wheel could never move. */
    c = ms_cfg_original;
    c.axle[2].wheel[1].slew_limit_radps = 1;  /* 1.5e-5 rad/s */
    p = ms_steer_params_default;
    p.step_us = 100;
    MS_CHECK_EQ_INT(ms_steer_init(&t, &c, &p), MS_STEER_E_PARAMS);
    MS_CHECK(memcmp(&t, &before, sizeof t) == 0);

    /* Reset state: all wheels 0, full authority; reset keeps cfg and params. */
    MS_CHECK_EQ_INT(ms_steer_init(&s, &ms_cfg_original, &ms_steer_params_default), MS_STEER_OK);
    for (int a = 0; a < MS_MAX_AXLES; a++)
        for (int w = 0; w < 2; w++)
            MS_CHECK_EQ_INT(ms_steer_angle(&s, (unsigned)a, (unsigned)w), 0);
    ms_steer_output o;
    for (uint32_t k = 0; k < 50; k++)
        step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, 5, MS_MAP_LINEAR, 0), k * 10000u, &o);
    MS_CHECK(ms_steer_angle(&s, 0, 0) != 0);
    ms_steer_reset(&s);
    MS_CHECK_EQ_INT(ms_steer_angle(&s, 0, 0), 0);
    MS_CHECK_EQ_INT(ms_steer_rear_authority(&s), MS_Q29_ONE);
    MS_CHECK(memcmp(ms_steer_config(&s), &ms_cfg_original, sizeof ms_cfg_original) == 0);
    /* NULL state or output. */
    ms_steer_input in = input(MS_DEMAND_FRACTION, 0, 5, MS_MAP_LINEAR, 0);
    MS_CHECK_EQ_INT(ms_steer_step(NULL, &in, 0, &o), MS_ST_BAD_INPUT | MS_ST_SAFE);
    MS_CHECK_EQ_INT(ms_steer_step(&s, &in, 0, NULL), MS_ST_BAD_INPUT | MS_ST_SAFE);
}

/* Linear mapping: every wheel is demand x its own maximum, right turns mirror. */
static void test_linear_mapping(void)
{
    ms_steer_cfg c = fast_cfg(&ms_cfg_original);
    ms_steer s;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &c, &ms_steer_params_default), MS_STEER_OK);
    const double fr[] = { 0.0, 0.25, 0.5, -0.5, 1.0, -1.0, 0.123456789, -0.987654321 };
    uint32_t now = 0;
    for (size_t i = 0; i < sizeof fr / sizeof fr[0]; i++) {
        ms_steer_output o;
        ms_q29_t f = tl_q29_rad(fr[i]);
        uint32_t st = step_at(&s, input(MS_DEMAND_FRACTION, f, 5.0, MS_MAP_LINEAR, 0), now += 10000, &o);
        MS_CHECK_EQ_INT(st & MS_ST_SAFE, 0);
        for (int a = 0; a < 4; a++) {
            double in = tl_rad(c.axle[a].max_inner_rad), out = tl_rad(c.axle[a].max_outer_rad);
            double fd = f / TL_Q29;
            double l = fd >= 0 ? fd * in : fd * out, r = fd >= 0 ? fd * out : fd * in;
            MS_CHECK_NEAR(o.angle_rad[a][MS_LEFT], l * TL_Q29, 0.5 + 1e-6);
            MS_CHECK_NEAR(o.angle_rad[a][MS_RIGHT], r * TL_Q29, 0.5 + 1e-6);
        }
        if (fr[i] == 1.0) /* full lock is exactly the configured maxima */
            for (int a = 0; a < 4; a++) {
                MS_CHECK_EQ_INT(o.angle_rad[a][MS_LEFT], c.axle[a].max_inner_rad);
                MS_CHECK_EQ_INT(o.angle_rad[a][MS_RIGHT], c.axle[a].max_outer_rad);
            }
        if (fr[i] == -1.0)
            for (int a = 0; a < 4; a++) {
                MS_CHECK_EQ_INT(o.angle_rad[a][MS_RIGHT], -c.axle[a].max_inner_rad);
                MS_CHECK_EQ_INT(o.angle_rad[a][MS_LEFT], -c.axle[a].max_outer_rad);
            }
    }
    /* Angle demand in linear mode: axle 1's inner wheel gets exactly the
     * demanded angle, every other wheel the same fraction of its maximum. */
    ms_steer_output o;
    ms_q29_t d = MS_Q29_MDEG(-13500);  /* right turn, half lock */
    step_at(&s, input(MS_DEMAND_ANGLE, d, 5.0, MS_MAP_LINEAR, 0), now += 10000, &o);
    MS_CHECK_EQ_INT(o.angle_rad[0][MS_RIGHT], d);
    MS_CHECK_NEAR(tl_deg(o.angle_rad[0][MS_LEFT]), -11.5, 1e-6);
    MS_CHECK_NEAR(tl_deg(o.angle_rad[3][MS_RIGHT]), 13.5, 1e-6);
    MS_CHECK_NEAR(tl_deg(o.angle_rad[3][MS_LEFT]), 11.5, 1e-6);
    /* Beyond axle 1's maximum: out of range. */
    uint32_t st = step_at(&s, input(MS_DEMAND_ANGLE, c.axle[0].max_inner_rad + 1, 5.0, MS_MAP_LINEAR, 0),
                          now += 10000, &o);
    MS_CHECK(st & MS_ST_DEMAND_RANGE);
    st = step_at(&s, input(MS_DEMAND_ANGLE, -c.axle[0].max_inner_rad, 5.0, MS_MAP_LINEAR, 0), now += 10000, &o);
    MS_CHECK_EQ_INT(st & MS_ST_SAFE, 0);
    MS_CHECK_EQ_INT(st & MS_ST_SATURATED, 0);
    /* Saturation is a safety net (validation keeps maxima inside the
     * mechanical limits): provoke it by lowering a limit behind validation's back. */
    s.cfg_.axle[0].wheel[MS_LEFT].mech_limit_rad = MS_Q29_MDEG(10000); /* white-box */
    st = step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, 5.0, MS_MAP_LINEAR, 0), now += 10000, &o);
    MS_CHECK(st & MS_ST_SATURATED);
    MS_CHECK_EQ_INT(o.angle_rad[0][MS_LEFT], MS_Q29_MDEG(10000));
    st = step_at(&s, input(MS_DEMAND_FRACTION, -MS_Q29_ONE, 5.0, MS_MAP_LINEAR, 0), now += 10000, &o);
    MS_CHECK(st & MS_ST_SATURATED);
    MS_CHECK_EQ_INT(o.angle_rad[0][MS_LEFT], -MS_Q29_MDEG(10000));
}

/* Intersection of the normals (lines through the wheel centre, perpendicular
 * to the wheel's heading) of two wheels; returns 0 when parallel. */
static int normal_meet(double x1, double y1, double d1, double x2, double y2, double d2, double *xi, double *yi)
{
    /* Normal direction of a wheel steered by d: (-sin d, cos d). */
    double ax = -sin(d1), ay = cos(d1), bx = -sin(d2), by = cos(d2);
    double den = ax * by - ay * bx;
    if (fabs(den) < 1e-12)
        return 0;
    double t = ((x2 - x1) * by - (y2 - y1) * bx) / den;
    *xi = x1 + t * ax;
    *yi = y1 + t * ay;
    return 1;
}

static void test_ackermann_consistency(void)
{
    /* An exactly-Ackermann 8x8: the maxima put every wheel's normal through
     * the turn centre (x_c, y_c) = (-300, 6100) mm at full left lock. */
    const double xc = -300.0, yc = 6100.0, w = 2400.0;
    ms_steer_cfg c = fast_cfg(&ms_cfg_original);
    for (int a = 0; a < 4; a++) {
        double dx = c.axle[a].x_mm - xc;
        c.axle[a].max_inner_rad = tl_q29_rad(atan(dx / (yc - w / 2)));
        c.axle[a].max_outer_rad = tl_q29_rad(atan(dx / (yc + w / 2)));
    }
    ms_steer s;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &c, &ms_steer_params_default), MS_STEER_OK);
    ms_steer_output o;
    uint32_t now = 0;
    step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, 5.0, MS_MAP_ACKERMANN, 0), now += 10000, &o);
    double worst_full = 0;
    for (int i = 0; i < 8; i++)
        for (int j = i + 1; j < 8; j++) {
            int ai = i / 2, aj = j / 2;
            double xi, yi;
            if (!normal_meet(c.axle[ai].x_mm, (i & 1) ? -w / 2 : w / 2, tl_rad(o.angle_rad[ai][i & 1]),
                             c.axle[aj].x_mm, (j & 1) ? -w / 2 : w / 2, tl_rad(o.angle_rad[aj][j & 1]), &xi, &yi))
                continue;
            double e = hypot(xi - xc, yi - yc);
            if (e > worst_full)
                worst_full = e;
        }
    MS_CHECK_MSG(worst_full <= 1.0, "full lock: normals meet within %.4f mm of the centre", worst_full);
    /* w/l of eq. 5.5 from the constants the step uses. */
    for (int a = 0; a < 4; a++) {
        double k = 1.0 / tan(fabs(tl_rad(c.axle[a].max_outer_rad))) - 1.0 / tan(fabs(tl_rad(c.axle[a].max_inner_rad)));
        ms_q29_t sprod, sdiff, k29;
        ms_q16_t k16;
        ms_steer_ackermann_consts(&s, (unsigned)a, &sprod, &sdiff);
        (void)ms_q16_div(sdiff, sprod, &k16);
        (void)ms_q29_div(sdiff, sprod, &k29);
        MS_CHECK_NEAR(k16 / TL_Q16, k, 2e-5);
        MS_CHECK_NEAR(k29 / TL_Q29, k, 1e-6 * k); /* relative: quantised sin products */
    }

    /* At every demand each axle's two normals meet on its Ackermann line
     * x = x_a - l_a, l_a = w / (cot o_max - cot i_max) (eq. 5.5), in both
     * directions, at any rear authority (speed). */
    double worst_line = 0, worst_cross = 0;
    const double kmh[] = { 5.0, 30.0 };
    for (int v = 0; v < 2; v++) {
        ms_steer_reset(&s);
        for (int k = -100; k <= 100; k++) {
            if (k > -2 && k < 2)
                continue;
            ms_q29_t f = (ms_q29_t)((int64_t)MS_Q29_ONE * k / 100);
            step_at(&s, input(MS_DEMAND_FRACTION, f, kmh[v], MS_MAP_ACKERMANN, 0), now += 10000, &o);
            for (int a = 0; a < 4; a++) {
                double l = w / (1.0 / tan(fabs(tl_rad(c.axle[a].max_outer_rad))) -
                                1.0 / tan(fabs(tl_rad(c.axle[a].max_inner_rad))));
                double xi, yi;
                if (!normal_meet(c.axle[a].x_mm, w / 2, tl_rad(o.angle_rad[a][0]), c.axle[a].x_mm, -w / 2,
                                 tl_rad(o.angle_rad[a][1]), &xi, &yi))
                    continue;
                double line_x = c.axle[a].x_mm - (c.axle[a].max_inner_rad > 0 ? l : -l);
                double e = fabs(xi - line_x);
                if (e > worst_line)
                    worst_line = e;
            }
            if (v == 0) {
                /* Across axles the METHOD.md rule (ratio of angles, not of
                 * tangents) is exact only at 0 and full lock: record the spread. */
                double x0, y0, x1, y1;
                if (normal_meet(c.axle[0].x_mm, w / 2, tl_rad(o.angle_rad[0][0]), c.axle[0].x_mm, -w / 2,
                                tl_rad(o.angle_rad[0][1]), &x0, &y0) &&
                    normal_meet(c.axle[1].x_mm, w / 2, tl_rad(o.angle_rad[1][0]), c.axle[1].x_mm, -w / 2,
                                tl_rad(o.angle_rad[1][1]), &x1, &y1) && abs(k) >= 20) {
                    double e = hypot(x1 - x0, y1 - y0) / hypot(x0 - c.axle[0].x_mm, y0);
                    if (e > worst_cross)
                        worst_cross = e;
                }
            }
        }
    }
    MS_CHECK_MSG(worst_line <= 1.0, "axle normals off their Ackermann line by %.4f mm", worst_line);
    printf("metric ackermann_full_lock_spread_mm=%.3g\nmetric ackermann_axle_line_err_mm=%.3g\n"
           "metric ackermann_cross_axle_spread_rel_20_100pct=%.4f\n", worst_full, worst_line, worst_cross);
}

/* Eq. 5.4 against double precision, maxima up to 60 deg, every demand. */
static void test_ackermann_accuracy(void)
{
    tl_rng r = { 777u };
    double worst = 0, worst_ratio = 0;
    for (int n = 0; n < 300; n++) {
        ms_steer_cfg c0;
        tl_random_cfg(&r, &c0, 1, 60);
        ms_steer_cfg c = fast_cfg(&c0);
        ms_steer s;
        if (ms_steer_init(&s, &c, &ms_steer_params_default) != MS_STEER_OK) {
            MS_CHECK_MSG(0, "random config %d rejected", n);
            continue;
        }
        unsigned ref = ms_steer_ref_axle(&s);
        uint32_t now = 0;
        for (int k = -200; k <= 200; k++) {
            ms_q29_t d = (ms_q29_t)((int64_t)c.axle[ref].max_inner_rad * k / 200);
            ms_steer_output o;
            uint32_t st = step_at(&s, input(MS_DEMAND_ANGLE, d, 5.0, MS_MAP_ACKERMANN, 0), now += 10000, &o);
            MS_CHECK_EQ_INT(st & (MS_ST_SAFE | MS_ST_RATE_LIMITED), 0);
            double f = (double)k / 200.0;
            for (unsigned a = 0; a < c.n_axles; a++) {
                const ms_axle_cfg *ax = &c.axle[a];
                if (!ax->steered) {
                    MS_CHECK(o.angle_rad[a][0] == 0 && o.angle_rad[a][1] == 0);
                    continue;
                }
                double auth = ax->low_speed_only ? o.rear_authority / TL_Q29 : 1.0;
                double im = fabs(tl_rad(ax->max_inner_rad)), om = fabs(tl_rad(ax->max_outer_rad));
                double kk = 1.0 / tan(om) - 1.0 / tan(im);
                double di = fabs(f) * im * auth;
                double dout = di == 0 ? 0 : atan(1.0 / (kk + 1.0 / tan(di)));
                double sg = (ax->max_inner_rad > 0) == (f >= 0) ? 1 : -1;
                int inner_w = f >= 0 ? MS_LEFT : MS_RIGHT;
                double ein = fabs(tl_rad(o.angle_rad[a][inner_w]) - sg * di) * 180 / TL_PI;
                double eout = fabs(tl_rad(o.angle_rad[a][1 - inner_w]) - sg * dout) * 180 / TL_PI;
                if (ein > worst_ratio) worst_ratio = ein;
                if (eout > worst) worst = eout;
            }
        }
    }
    MS_CHECK_MSG(worst <= 0.005, "outer wheel error %.3g deg", worst);
    MS_CHECK_MSG(worst_ratio <= 0.005, "inner wheel (ratio) error %.3g deg", worst_ratio);
    printf("metric ackermann_outer_err_deg=%.3g\nmetric ackermann_inner_err_deg=%.3g\n", worst, worst_ratio);
}

/* Right turns mirror left turns bit for bit, for any input sequence. */
static void test_mirror_symmetry(void)
{
    tl_rng r = { 4242u };
    long compared = 0;
    for (int n = 0; n < 100; n++) {
        ms_steer_cfg c;
        tl_random_cfg(&r, &c, 1, 45);
        ms_steer_params p = ms_steer_params_default;
        if (n % 2)
            tl_random_strategy(&r, &p);  /* every strategy mirrors too */
        ms_steer a, b;
        MS_CHECK_EQ_INT(ms_steer_init(&a, &c, &p), MS_STEER_OK);
        MS_CHECK_EQ_INT(ms_steer_init(&b, &c, &p), MS_STEER_OK);
        ms_steer_input in = input(MS_DEMAND_FRACTION, 0, 10, MS_MAP_LINEAR, 0);
        double kmh = (n % 2) ? tl_range(&r, 0, 100) : 10;
        for (uint32_t k = 0; k < 2000; k++) {
            uint32_t now = k * 10000u;
            if (k % 400 == 0) {
                in.mapping = (tl_next(&r) & 1) ? MS_MAP_ACKERMANN : MS_MAP_LINEAR;
                in.demand_kind = (tl_next(&r) & 1) ? MS_DEMAND_ANGLE : MS_DEMAND_FRACTION;
            }
            ms_q29_t lim = in.demand_kind == MS_DEMAND_FRACTION ? MS_Q29_ONE
                                                                : abs(c.axle[ms_steer_ref_axle(&a)].max_inner_rad);
            if (tl_next(&r) % 50 == 0)
                in.demand = (ms_q29_t)((int64_t)lim * tl_range(&r, -1100, 1100) / 1000);
            kmh += tl_range(&r, -100, 100) / 100.0;
            if (kmh < 0) kmh = 0;
            if (kmh > ((n % 2) ? 110 : 60)) kmh = (n % 2) ? 110 : 60;
            in.speed_mps = tl_kmh(kmh);
            in.speed_time_us = now;
            if (tl_next(&r) % 300 != 0) /* sometimes a stale demand */
                in.demand_time_us = now;
            ms_steer_input im = in;
            im.demand = -in.demand;
            ms_steer_output oa, ob;
            uint32_t sa = ms_steer_step(&a, &in, now, &oa);
            uint32_t sb = ms_steer_step(&b, &im, now, &ob);
            MS_CHECK_EQ_INT(sa, sb);
            MS_CHECK_EQ_INT(oa.rear_authority, ob.rear_authority);
            for (int x = 0; x < MS_MAX_AXLES; x++) {
                MS_CHECK_EQ_INT(oa.angle_rad[x][MS_LEFT], -ob.angle_rad[x][MS_RIGHT]);
                MS_CHECK_EQ_INT(oa.angle_rad[x][MS_RIGHT], -ob.angle_rad[x][MS_LEFT]);
            }
            compared++;
            if (ms_t.failed)
                return;
        }
    }
    printf("metric mirror_steps=%ld\n", compared);
}

/* Property: over 10^6 seeded random steps (random configs, step lengths,
 * demands, speeds, dropouts, modes) no wheel ever exceeds its mechanical
 * limit or its slew rate, unsteered wheels stay 0, and the status is
 * consistent with the safe-state rules. */
static void test_limits_property(void)
{
    tl_rng r = { 20261212u };
    const long total = 1000000;
    long steps = 0, safe_steps = 0, rate_steps = 0, sat_steps = 0, strategies[3] = { 0, 0, 0 };
    double worst_da_excess = 0.0;
    while (steps < total) {
        ms_steer_cfg c;
        tl_random_cfg(&r, &c, 0, 60);
        ms_steer_params p = ms_steer_params_default;
        p.step_us = (uint32_t)tl_range(&r, 1000, 20000);
        p.demand_timeout_us = p.step_us * (uint32_t)tl_range(&r, 1, 6);
        p.speed_timeout_us = p.step_us * (uint32_t)tl_range(&r, 1, 6);
        tl_random_strategy(&r, &p);
        strategies[p.aws_strategy]++;
        const double slope = tl_schedule_slope(&p);
        ms_steer s;
        if (ms_steer_init(&s, &c, &p) != MS_STEER_OK) {
            MS_CHECK_MSG(0, "random config rejected");
            return;
        }
        ms_q29_t prev_auth = ms_steer_rear_authority(&s);
        double prev_v = -1.0;   /* |speed| of the last step that updated the authority (m/s) */
        ms_steer_input in = input(MS_DEMAND_FRACTION, 0, 10, MS_MAP_LINEAR, 0);
        ms_q29_t prev[MS_MAX_AXLES][2] = { { 0 } };
        double kmh = tl_range(&r, 0, 100);
        uint32_t now = tl_next(&r);  /* any start time: wrap-around included */
        int dropout = 0;
        for (int k = 0; k < 10000 && steps < total; k++, steps++) {
            now += p.step_us;
            uint32_t ev = tl_next(&r) % 1000u;
            if (ev < 5)
                in.mapping = (ms_mapping)(tl_next(&r) & 1);
            else if (ev < 10)
                in.demand_kind = (ms_demand_kind)(tl_next(&r) & 1);
            else if (ev < 12)
                in.mapping = (ms_mapping)7;  /* corrupt mode */
            else if (ev < 20)
                dropout = tl_range(&r, 1, 10);
            ms_q29_t lim = in.demand_kind == MS_DEMAND_FRACTION ? MS_Q29_ONE
                                                                : abs(c.axle[ms_steer_ref_axle(&s)].max_inner_rad);
            if (ev >= 900) /* jumps anywhere, sometimes out of range */
                in.demand = (ms_q29_t)((int64_t)lim * tl_range(&r, -1050, 1050) / 1000);
            kmh += tl_range(&r, -200, 200) / 100.0;
            if (ev >= 20 && ev < 25)
                kmh = tl_range(&r, 0, 130);
            if (kmh < 0) kmh = 0;
            in.speed_mps = tl_kmh((ev & 1) ? kmh : -kmh * 0.1);
            in.speed_valid = ev != 30;
            if (dropout > 0) {
                dropout--;
            } else {
                in.demand_time_us = now - (uint32_t)tl_range(&r, 0, (int32_t)p.step_us);
                in.speed_time_us = now;
            }
            ms_steer_output o;
            uint32_t st = ms_steer_step(&s, (ev == 31) ? NULL : &in, now, &o);
            MS_CHECK_EQ_INT(st, o.status);
            uint32_t reasons = MS_ST_DEMAND_TIMEOUT | MS_ST_DEMAND_RANGE | MS_ST_SPEED_MISSING |
                               MS_ST_SPEED_RANGE | MS_ST_BAD_INPUT;
            MS_CHECK_EQ_INT(!!(st & MS_ST_SAFE), !!(st & reasons));
            safe_steps += !!(st & MS_ST_SAFE);
            rate_steps += !!(st & MS_ST_RATE_LIMITED);
            sat_steps += !!(st & MS_ST_SATURATED);
            for (unsigned a = 0; a < MS_MAX_AXLES; a++) {
                for (int w = 0; w < 2; w++) {
                    ms_q29_t v = o.angle_rad[a][w];
                    if (a >= c.n_axles || !c.axle[a].steered) {
                        MS_CHECK_EQ_INT(v, 0);
                        continue;
                    }
                    const ms_wheel_cfg *wc = &c.axle[a].wheel[w];
                    MS_CHECK_MSG(abs(v) <= wc->mech_limit_rad, "axle %u wheel %d: %d beyond %d", a, w, v,
                                 wc->mech_limit_rad);
                    int64_t dv = (int64_t)v - prev[a][w];
                    if (dv < 0) dv = -dv;
                    /* |dv| / step <= slew, in exact integers:
                     * dv/2^29 rad * 1e6 / step_us <= slew/2^16 rad/s. */
                    MS_CHECK_MSG(dv * 1000000 <= (int64_t)wc->slew_limit_radps * 8192 * p.step_us,
                                 "axle %u wheel %d moved %lld in one step", a, w, (long long)dv);
                    if (st & MS_ST_SAFE) {
                        if (!c.axle[a].low_speed_only) /* fronts hold */
                            MS_CHECK_EQ_INT(v, prev[a][w]);
                        else /* rears only approach 0 */
                            MS_CHECK(abs(v) <= abs(prev[a][w]) && (int64_t)v * prev[a][w] >= 0);
                    }
                    prev[a][w] = v;
                }
            }
            const ms_q29_t amin = p.aws_strategy == MS_AWS_PHASE ? -p.aws_inphase_gain : 0;
            MS_CHECK(o.rear_authority >= amin && o.rear_authority <= MS_Q29_ONE);
            if (p.aws_strategy == MS_AWS_LOCKED)
                MS_CHECK_EQ_INT(o.rear_authority, 0);
            /* No jump at any transition speed: between two steps that update it the
             * authority moves by at most the schedule's steepest slope times the change
             * of |speed| (plus rounding); in the safe state it holds. */
            if (st & MS_ST_SAFE) {
                MS_CHECK_EQ_INT(o.rear_authority, prev_auth);
            } else {
                const double v = fabs(in.speed_mps / TL_Q16);
                if (prev_v >= 0.0) {
                    const double da = fabs((double)o.rear_authority - prev_auth) / TL_Q29;
                    const double excess = da - slope * fabs(v - prev_v);
                    if (excess > worst_da_excess)
                        worst_da_excess = excess;
                    MS_CHECK_MSG(excess <= 8.0 / TL_Q29, "authority moved %.9f for |v| %.4f -> %.4f m/s (slope %.4f)",
                                 da, prev_v, v, slope);
                }
                prev_v = v;
            }
            prev_auth = o.rear_authority;
            if (ms_t.failed)
                return;
        }
    }
    MS_CHECK(strategies[0] > 10 && strategies[1] > 10 && strategies[2] > 10);
    printf("metric property_strategies_fade_phase_locked=%ld,%ld,%ld\n"
           "metric property_authority_excess_over_slope=%.3g\n", strategies[0], strategies[1], strategies[2],
           worst_da_excess);
    /* The property is only meaningful if the random inputs reached the limits. */
    MS_CHECK(safe_steps > 1000 && rate_steps > 1000);
    printf("metric property_steps=%ld\nmetric property_safe_steps=%ld\nmetric property_rate_limited_steps=%ld\n"
           "metric property_saturated_steps=%ld\n", steps, safe_steps, rate_steps, sat_steps);
}

/* AWS: authority 1 below the fade start, 0 above the end, linear between;
 * the falling branch is lowered by the hysteresis; a speed reversal inside the
 * band holds the authority; nothing jumps (checked with slew limits that never
 * bind, so the limiter cannot hide a jump). */
static void test_aws_blend(void)
{
    ms_steer_cfg c = fast_cfg(&ms_cfg_original);
    ms_steer s;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &c, &ms_steer_params_default), MS_STEER_OK);
    const double start = 20, end = 40, hyst = 3;
    ms_steer_output o, prev;
    uint32_t now = 0;
    double kmh = 0, dv = 0.01;
    step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, kmh, MS_MAP_LINEAR, 0), now += 10000, &prev);
    MS_CHECK_EQ_INT(prev.rear_authority, MS_Q29_ONE);
    double worst_jump = 0;
    /* 0 -> 50 -> 30 -> 35 -> 0 km/h */
    const double leg_end[] = { 50, 30, 35, 0 };
    for (int leg = 0; leg < 4; leg++) {
        double dir = leg_end[leg] > kmh ? 1 : -1;
        while ((dir > 0 && kmh < leg_end[leg]) || (dir < 0 && kmh > leg_end[leg])) {
            kmh += dir * dv;
            uint32_t st = step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, kmh, MS_MAP_LINEAR, 0), now += 10000, &o);
            MS_CHECK_EQ_INT(st & (MS_ST_SAFE | MS_ST_RATE_LIMITED), 0);
            /* Lipschitz bound: |da| <= dv / (end - start) (+ rounding). */
            double da = fabs((double)o.rear_authority - prev.rear_authority) / TL_Q29;
            MS_CHECK_MSG(da <= dv / (end - start) * 1.01 + 4 / TL_Q29, "authority jumped by %.6f at %.2f km/h", da, kmh);
            for (int a = 2; a < 4; a++)
                for (int w = 0; w < 2; w++) {
                    double dw = fabs((double)o.angle_rad[a][w] - prev.angle_rad[a][w]) / TL_Q29;
                    double bound = fabs(tl_rad(c.axle[a].max_inner_rad)) * (dv / (end - start)) * 1.01 + 4 / TL_Q29;
                    if (dw > worst_jump) worst_jump = dw;
                    MS_CHECK_MSG(dw <= bound, "rear wheel jumped %.3g rad at %.2f km/h", dw, kmh);
                }
            /* Fronts never fade. */
            MS_CHECK_EQ_INT(o.angle_rad[0][0], c.axle[0].max_inner_rad);
            MS_CHECK_EQ_INT(o.angle_rad[1][1], c.axle[1].max_outer_rad);
            double a = o.rear_authority / TL_Q29;
            double up = kmh <= start ? 1 : kmh >= end ? 0 : (end - kmh) / (end - start);
            double lo_v = kmh + hyst;
            double down = lo_v <= start ? 1 : lo_v >= end ? 0 : (end - lo_v) / (end - start);
            /* Always between the two branches. */
            MS_CHECK_MSG(a <= up + 1e-3 && a >= down - 1e-3, "authority %.4f outside [%.4f, %.4f] at %.2f km/h",
                         a, down, up, kmh);
            if (leg == 0) /* rising: on the upper branch */
                MS_CHECK_NEAR(a, up, 1e-3);
            if (leg == 3 && kmh < 30 - hyst - 0.05) /* falling past the held region: lower branch */
                MS_CHECK_NEAR(a, down, 1e-3);
            MS_CHECK_EQ_INT(!!(st & MS_ST_REAR_FADED), o.rear_authority < MS_Q29_ONE);
            prev = o;
        }
        if (leg == 0)
            MS_CHECK_EQ_INT(o.rear_authority, 0);  /* 50 km/h: rear axles at 0 */
        if (leg == 0)
            MS_CHECK(o.angle_rad[3][0] == 0 && o.angle_rad[2][1] == 0);
    }
    /* Falling from 50 to 30 km/h keeps a = 0 down to the falling branch's end
     * (40 - 3 = 37 km/h) and then follows it: at 30 km/h a = (37 - 30) / 20. */
    MS_CHECK_EQ_INT(o.rear_authority, MS_Q29_ONE);  /* back at 0 km/h */
    ms_steer_reset(&s);
    const ms_steer_input base = input(MS_DEMAND_FRACTION, MS_Q29_ONE, 0, MS_MAP_LINEAR, 0);
    ms_steer_input b = base;
    for (int v2 = 100; v2 >= 60; v2--) { /* 50 -> 30 km/h in 0.5 km/h steps */
        b.speed_mps = tl_kmh(v2 * 0.5);
        step_at(&s, b, now += 10000, &o);
    }
    MS_CHECK_NEAR(o.rear_authority / TL_Q29, 0.35, 1e-3);
    /* Speed reverses inside the band: the authority holds until the rising
     * branch comes down to it, (40 - v) / 20 = 0.35 at 33 km/h. */
    for (int v2 = 61; v2 <= 66; v2++) {
        b.speed_mps = tl_kmh(v2 * 0.5);
        step_at(&s, b, now += 10000, &o);
        MS_CHECK_NEAR(o.rear_authority / TL_Q29, 0.35, 1e-3);
    }
    b.speed_mps = tl_kmh(36.0); /* until the upper branch takes it down: (40-36)/20 */
    step_at(&s, b, now += 10000, &o);
    MS_CHECK_NEAR(o.rear_authority / TL_Q29, 0.2, 1e-3);
    /* Reversing speed counts by magnitude. */
    step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, -50, MS_MAP_LINEAR, 0), now += 10000, &o);
    MS_CHECK_EQ_INT(o.rear_authority, 0);
    printf("metric aws_max_rear_change_rad_per_0.01kmh=%.3g\n", worst_jump);
}

/* The other strategies.  Counter- to in-phase (fade 20 -> 40 km/h, in phase from
 * 50 km/h to a quarter of the counter-phase angle at 70 km/h, 3 km/h of
 * hysteresis): the authority follows the rising curve up, the curve lowered by
 * the hysteresis down, holds in between, crosses 0 without a jump and makes
 * the rear axles steer with the front (same sign) above 50 km/h, in both
 * mappings and both directions; nothing moves faster than the steepest slope
 * of the schedule allows (slew limits that never bind).  Locked: the rear
 * axles stay at 0 at every speed and the status says they are faded. */
static void test_aws_strategies(void)
{
    ms_steer_cfg c = fast_cfg(&ms_cfg_original);
    ms_steer_params p = ms_steer_params_default;
    p.aws_strategy = MS_AWS_PHASE;
    p.aws_inphase_start_mps = tl_kmh(50);
    p.aws_inphase_end_mps = tl_kmh(70);
    p.aws_inphase_gain = MS_Q29_ONE / 4;
    ms_steer s;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &c, &p), MS_STEER_OK);
    MS_CHECK_EQ_INT(ms_steer_rear_authority(&s), MS_Q29_ONE);
    const double slope = tl_schedule_slope(&p), hyst = p.aws_hysteresis_mps / TL_Q16;
    MS_CHECK_NEAR(slope / 3.6, 1.0 / 20.0, 1e-6);   /* the fade's 1 per 20 km/h is the steeper */
    ms_steer_output o = { 0 }, prev = { 0 };   /* zeroed: cppcheck cannot see the loops always run */
    uint32_t now = 0;
    double kmh = 0;
    const double dv = 0.01;
    for (int map = 0; map < 2; map++) {
        ms_steer_reset(&s);
        kmh = 0;
        const ms_mapping m = map ? MS_MAP_ACKERMANN : MS_MAP_LINEAR;
        const ms_q29_t dem = map ? MS_Q29_ONE / 2 : -MS_Q29_ONE / 2;  /* left, then right */
        step_at(&s, input(MS_DEMAND_FRACTION, dem, 0, m, 0), now += 10000, &prev);
        double worst = 0;
        int crossed = 0;
        /* 0 -> 100 -> 45 -> 60 -> 0 km/h */
        const double leg_end[] = { 100, 45, 60, 0 };
        for (int leg = 0; leg < 4; leg++) {
            const double dir = leg_end[leg] > kmh ? 1 : -1;
            while ((dir > 0 && kmh < leg_end[leg] - 1e-9) || (dir < 0 && kmh > leg_end[leg] + 1e-9)) {
                kmh += dir * dv;
                const uint32_t st = step_at(&s, input(MS_DEMAND_FRACTION, dem, kmh, m, 0), now += 10000, &o);
                MS_CHECK_EQ_INT(st & (MS_ST_SAFE | MS_ST_RATE_LIMITED), 0);
                const double a = o.rear_authority / TL_Q29, v = kmh / 3.6;
                const double up = tl_schedule(&p, v, 0), down = tl_schedule(&p, v, hyst);
                MS_CHECK_MSG(a <= up + 2e-5 && a >= down - 2e-5, "authority %.6f outside [%.6f, %.6f] at %.2f km/h",
                             a, down, up, kmh);
                if (leg == 0)
                    MS_CHECK_NEAR(a, up, 2e-5);
                if (leg == 3 && kmh < 45 - 3 - 0.05)   /* below the held region: the lower curve */
                    MS_CHECK_NEAR(a, down, 2e-5);
                const double da = fabs((double)o.rear_authority - prev.rear_authority) / TL_Q29;
                MS_CHECK_MSG(da <= slope * dv / 3.6 * 1.01 + 4 / TL_Q29, "authority jumped by %.6g at %.2f km/h", da, kmh);
                for (int ax = 2; ax < 4; ax++)
                    for (int w = 0; w < 2; w++) {
                        const double dw = fabs((double)o.angle_rad[ax][w] - prev.angle_rad[ax][w]) / TL_Q29;
                        const double bound = fabs(tl_rad(c.axle[ax].max_inner_rad)) * slope * dv / 3.6 * 1.01 + 8 / TL_Q29;
                        if (dw > worst)
                            worst = dw;
                        MS_CHECK_MSG(dw <= bound, "rear wheel jumped %.3g rad at %.2f km/h", dw, kmh);
                    }
                /* the rear axles' sign: against the front below the crossing, with it above */
                const int front = o.angle_rad[0][0] > 0 ? 1 : -1;
                for (int ax = 2; ax < 4; ax++)
                    for (int w = 0; w < 2; w++) {
                        const ms_q29_t rw = o.angle_rad[ax][w];
                        if (a > 1e-6)
                            MS_CHECK_MSG((rw > 0 ? 1 : -1) == -front, "axle %d not counter-phase at %.2f km/h", ax + 1, kmh);
                        else if (a < -1e-6)
                            MS_CHECK_MSG((rw > 0 ? 1 : -1) == front, "axle %d not in phase at %.2f km/h", ax + 1, kmh);
                        else
                            MS_CHECK(abs(rw) <= 8);
                    }
                if (a < -1e-6)
                    crossed = 1;
                MS_CHECK_EQ_INT(!!(st & MS_ST_REAR_FADED), o.rear_authority < MS_Q29_ONE);
                /* the fronts never follow the schedule */
                MS_CHECK_EQ_INT(o.angle_rad[0][0], prev.angle_rad[0][0]);
                prev = o;
            }
            if (leg == 0) {   /* 100 km/h: a quarter of the counter-phase angle, in phase */
                MS_CHECK_EQ_INT(o.rear_authority, -MS_Q29_ONE / 4);
                if (m == MS_MAP_LINEAR) {   /* right turn: every wheel demand x its maximum x authority */
                    MS_CHECK_EQ_INT(o.angle_rad[3][MS_LEFT],
                                    -ms_q29_mul_sat(ms_q29_mul_sat(MS_Q29_ONE / 2, c.axle[3].max_outer_rad, NULL),
                                                    -MS_Q29_ONE / 4, NULL));
                }
            }
        }
        MS_CHECK(crossed);
        MS_CHECK_EQ_INT(o.rear_authority, MS_Q29_ONE);  /* back at 0 km/h: full counter-phase */
        printf("metric aws_phase_max_rear_change_rad_per_0.01kmh_%s=%.3g\n", map ? "ackermann" : "linear", worst);
    }
    /* Falling from 100 to 45 km/h: on the lower curve, (45 + 3 - 50) / 20 ... = 0 there (in [40, 50] km/h
     * the curve is 0); rising again to 52 km/h holds 0 until the upper curve leaves 0 at 50 km/h. */
    ms_steer_reset(&s);
    ms_steer_input b = input(MS_DEMAND_FRACTION, MS_Q29_ONE, 0, MS_MAP_LINEAR, 0);
    for (int v2 = 200; v2 >= 120; v2--) { /* 100 -> 60 km/h in 0.5 km/h steps */
        b.speed_mps = tl_kmh(v2 * 0.5);
        step_at(&s, b, now += 10000, &o);
    }
    /* lower curve at 60 km/h: the in-phase ramp lowered by 3 km/h, -(60 + 3 - 50)/20 / 4 */
    MS_CHECK_NEAR(o.rear_authority / TL_Q29, -0.25 * 13.0 / 20.0, 2e-5);
    b.speed_mps = tl_kmh(61.0);   /* inside the band: holds */
    step_at(&s, b, now += 10000, &o);
    MS_CHECK_NEAR(o.rear_authority / TL_Q29, -0.25 * 13.0 / 20.0, 2e-5);
    b.speed_mps = tl_kmh(64.0);   /* the upper curve takes it on: -(64 - 50)/20 / 4 */
    step_at(&s, b, now += 10000, &o);
    MS_CHECK_NEAR(o.rear_authority / TL_Q29, -0.25 * 14.0 / 20.0, 2e-5);

    /* Locked: the rear axles never steer, at any speed; the fronts as before. */
    p = ms_steer_params_default;
    p.aws_strategy = MS_AWS_LOCKED;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &c, &p), MS_STEER_OK);
    MS_CHECK_EQ_INT(ms_steer_rear_authority(&s), 0);
    ms_steer f;
    MS_CHECK_EQ_INT(ms_steer_init(&f, &c, &ms_steer_params_default), MS_STEER_OK);
    for (int k = 0; k <= 1000; k++) {
        const double v = k * 0.1;
        ms_steer_output of;
        const uint32_t st = step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, v, MS_MAP_ACKERMANN, 0), now += 10000, &o);
        step_at(&f, input(MS_DEMAND_FRACTION, MS_Q29_ONE, v, MS_MAP_ACKERMANN, 0), now, &of);
        MS_CHECK_EQ_INT(o.rear_authority, 0);
        MS_CHECK(st & MS_ST_REAR_FADED);
        for (int w = 0; w < 2; w++) {
            MS_CHECK_EQ_INT(o.angle_rad[2][w], 0);
            MS_CHECK_EQ_INT(o.angle_rad[3][w], 0);
            MS_CHECK_EQ_INT(o.angle_rad[0][w], of.angle_rad[0][w]);
            MS_CHECK_EQ_INT(o.angle_rad[1][w], of.angle_rad[1][w]);
        }
        if (ms_t.failed)
            return;
    }
}

/* Any strategy with the default (binding) slew limits: a speed step from 10 to
 * 80 km/h and back moves every wheel by at most its slew limit per step; the
 * counter- to in-phase strategy takes the 27 deg rear wheel through 0 to its
 * in-phase angle (a quarter of 23 deg on the now outer side) at 40 deg/s. */
static void test_aws_strategy_no_jump(void)
{
    for (int kind = 0; kind < 3; kind++) {
        ms_steer_params p = ms_steer_params_default;
        p.aws_strategy = (ms_aws_strategy)kind;
        if (kind == MS_AWS_PHASE) {
            p.aws_inphase_start_mps = tl_kmh(50);
            p.aws_inphase_end_mps = tl_kmh(70);
            p.aws_inphase_gain = MS_Q29_ONE / 4;
        }
        ms_steer s;
        MS_CHECK_EQ_INT(ms_steer_init(&s, &ms_cfg_original, &p), MS_STEER_OK);
        ms_steer_output o, prev;
        uint32_t now = 0;
        for (int k = 0; k < 200; k++)
            step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, 10, MS_MAP_LINEAR, 0), now += 10000, &prev);
        MS_CHECK_EQ_INT(prev.angle_rad[3][0], kind == MS_AWS_LOCKED ? 0 : ms_cfg_original.axle[3].max_inner_rad);
        for (int leg = 0; leg < 2; leg++) {
            const double kmh = leg ? 10 : 80;
            for (int k = 0; k < 200; k++) {
                step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, kmh, MS_MAP_LINEAR, 0), now += 10000, &o);
                for (int a = 0; a < 4; a++)
                    for (int w = 0; w < 2; w++)
                        MS_CHECK(abs(o.angle_rad[a][w] - prev.angle_rad[a][w]) <=
                                 ms_steer_slew_step(&s, (unsigned)a, (unsigned)w));
                prev = o;
            }
            if (leg == 0) {
                const ms_q29_t want = kind == MS_AWS_PHASE
                    ? ms_q29_mul_sat(ms_cfg_original.axle[3].max_inner_rad, -MS_Q29_ONE / 4, NULL) : 0;
                MS_CHECK_EQ_INT(o.angle_rad[3][0], want);   /* linear: demand 1 x max x authority */
                MS_CHECK(kind != MS_AWS_PHASE || o.angle_rad[3][0] > 0);
            } else {
                MS_CHECK_EQ_INT(o.angle_rad[3][0], kind == MS_AWS_LOCKED ? 0 : ms_cfg_original.axle[3].max_inner_rad);
            }
        }
    }
}

/* With the default (binding) slew limits, a step change of speed across the
 * whole fade band still moves every wheel by at most its slew limit. */
static void test_aws_no_jump_default_limits(void)
{
    ms_steer s;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &ms_cfg_original, &ms_steer_params_default), MS_STEER_OK);
    ms_steer_output o, prev;
    uint32_t now = 0;
    for (int k = 0; k < 200; k++)
        step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, 10, MS_MAP_ACKERMANN, 0), now += 10000, &prev);
    MS_CHECK_EQ_INT(prev.angle_rad[3][0], ms_cfg_original.axle[3].max_inner_rad);
    int steps_to_zero = 0;
    for (int k = 0; k < 200; k++) {
        step_at(&s, input(MS_DEMAND_FRACTION, MS_Q29_ONE, 80, MS_MAP_ACKERMANN, 0), now += 10000, &o);
        for (int a = 0; a < 4; a++)
            for (int w = 0; w < 2; w++)
                MS_CHECK(abs(o.angle_rad[a][w] - prev.angle_rad[a][w]) <= ms_steer_slew_step(&s, (unsigned)a, (unsigned)w));
        if (o.angle_rad[3][0] != 0)
            steps_to_zero = k + 1;
        prev = o;
    }
    /* 27 deg at 40 deg/s: 0.675 s = 68 steps of 10 ms. */
    MS_CHECK_EQ_INT(steps_to_zero + 1, 68);
    MS_CHECK_EQ_INT(o.angle_rad[3][0], 0);
    MS_CHECK_EQ_INT(o.angle_rad[2][1], 0);
    MS_CHECK_EQ_INT(o.angle_rad[0][0], ms_cfg_original.axle[0].max_inner_rad);
}

/* Supervision: timeout, safe state (fronts hold, rears ramp to 0), recovery. */
static void test_timeout_and_safe_state(void)
{
    ms_steer s;
    const ms_steer_params *p = &ms_steer_params_default;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &ms_cfg_original, p), MS_STEER_OK);
    ms_steer_output o;
    uint32_t now = 0xFFFF0000u;  /* the clock wraps during the test */
    ms_steer_input in = input(MS_DEMAND_FRACTION, MS_Q29_ONE / 2, 10, MS_MAP_ACKERMANN, now);
    uint32_t st = 0;
    for (int k = 0; k < 100; k++) {
        now += p->step_us;
        in.demand_time_us = in.speed_time_us = now;
        st = ms_steer_step(&s, &in, now, &o);
    }
    MS_CHECK_EQ_INT(st, 0);
    ms_steer_output settled = o;
    /* Demand stops arriving (the speed keeps coming). */
    uint32_t t_last = in.demand_time_us;
    int k_safe = -1;
    for (int k = 1; k <= 10; k++) {
        now += p->step_us;
        in.speed_time_us = now;
        st = ms_steer_step(&s, &in, now, &o);
        if ((st & MS_ST_SAFE) && k_safe < 0)
            k_safe = k;
    }
    /* Age 50 ms is still fresh; 60 ms (the 6th step) is stale. */
    MS_CHECK_EQ_INT(k_safe, (int)(p->demand_timeout_us / p->step_us) + 1);
    MS_CHECK_EQ_INT(st & ~(uint32_t)MS_ST_RATE_LIMITED, MS_ST_SAFE | MS_ST_DEMAND_TIMEOUT);
    MS_CHECK(now - t_last > p->demand_timeout_us);
    /* Fronts hold exactly; rears ramp to 0 at exactly their slew rate. */
    ms_steer_reset(&s);
    (void)settled;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &ms_cfg_original, p), MS_STEER_OK);
    in = input(MS_DEMAND_FRACTION, MS_Q29_ONE / 2, 10, MS_MAP_ACKERMANN, now);
    for (int k = 0; k < 100; k++) {
        now += p->step_us;
        in.demand_time_us = in.speed_time_us = now;
        ms_steer_step(&s, &in, now, &o);
    }
    ms_steer_output held = o, prev = o;
    in.speed_valid = false;  /* the speed signal drops out */
    int rear_zero_at = -1;
    for (int k = 1; k <= 60; k++) {
        now += p->step_us;
        in.demand_time_us = now;
        st = ms_steer_step(&s, &in, now, &o);
        MS_CHECK_EQ_INT(st & ~(uint32_t)MS_ST_RATE_LIMITED, MS_ST_SAFE | MS_ST_SPEED_MISSING);
        for (int w = 0; w < 2; w++) {
            MS_CHECK_EQ_INT(o.angle_rad[0][w], held.angle_rad[0][w]);
            MS_CHECK_EQ_INT(o.angle_rad[1][w], held.angle_rad[1][w]);
            for (int a = 2; a < 4; a++) {
                int32_t expect = prev.angle_rad[a][w];
                int32_t d = ms_steer_slew_step(&s, (unsigned)a, (unsigned)w);
                expect = expect > d ? expect - d : expect < -d ? expect + d : 0;
                MS_CHECK_EQ_INT(o.angle_rad[a][w], expect);
            }
        }
        if (o.angle_rad[3][0] == 0 && rear_zero_at < 0)
            rear_zero_at = k;
        prev = o;
    }
    /* 13.5 deg at 40 deg/s = 0.3375 s: 34 steps. */
    MS_CHECK_EQ_INT(rear_zero_at, 34);
    MS_CHECK_EQ_INT(o.angle_rad[2][0], 0);
    /* Recovery: valid input returns, the rears come back at their rate. */
    in.speed_valid = true;
    now += p->step_us;
    in.demand_time_us = in.speed_time_us = now;
    st = ms_steer_step(&s, &in, now, &o);
    MS_CHECK_EQ_INT(st & MS_ST_SAFE, 0);
    MS_CHECK(st & MS_ST_RATE_LIMITED);
    MS_CHECK_EQ_INT(abs(o.angle_rad[3][0]), ms_steer_slew_step(&s, 3, 0));
    MS_CHECK_EQ_INT(o.angle_rad[0][0], held.angle_rad[0][0]);
    for (int k = 0; k < 100; k++) {
        now += p->step_us;
        in.demand_time_us = in.speed_time_us = now;
        st = ms_steer_step(&s, &in, now, &o);
    }
    MS_CHECK_EQ_INT(st, 0);
    MS_CHECK(memcmp(o.angle_rad, held.angle_rad, sizeof o.angle_rad) == 0);

    /* Each other reason: its bit, the safe bit, and recovery on the next good step. */
    struct { const char *name; uint32_t bit; int kind; } cases[] = {
        { "demand > 1", MS_ST_DEMAND_RANGE, 0 },      { "demand < -1", MS_ST_DEMAND_RANGE, 1 },
        { "angle > max", MS_ST_DEMAND_RANGE, 2 },     { "speed > max", MS_ST_SPEED_RANGE, 3 },
        { "speed < -max", MS_ST_SPEED_RANGE, 4 },     { "speed stale", MS_ST_SPEED_MISSING, 5 },
        { "demand from the future", MS_ST_DEMAND_TIMEOUT, 6 }, { "input NULL", MS_ST_BAD_INPUT, 7 },
        { "bad mapping", MS_ST_BAD_INPUT, 8 },        { "bad demand kind", MS_ST_BAD_INPUT, 9 },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ms_steer_input b = input(MS_DEMAND_FRACTION, MS_Q29_ONE / 2, 10, MS_MAP_ACKERMANN, 0);
        now += p->step_us;
        b.demand_time_us = b.speed_time_us = now;
        switch (cases[i].kind) {
        case 0: b.demand = MS_Q29_ONE + 1; break;
        case 1: b.demand = -MS_Q29_ONE - 1; break;
        case 2: b.demand_kind = MS_DEMAND_ANGLE; b.demand = ms_cfg_original.axle[0].max_inner_rad + 1; break;
        case 3: b.speed_mps = p->speed_max_mps + 1; break;
        case 4: b.speed_mps = -p->speed_max_mps - 1; break;
        case 5: b.speed_time_us = now - p->speed_timeout_us - 1; break;
        case 6: b.demand_time_us = now + 1; break;
        case 8: b.mapping = (ms_mapping)2; break;
        case 9: b.demand_kind = (ms_demand_kind)5; break;
        default: break;
        }
        ms_steer_output last = o;
        st = ms_steer_step(&s, cases[i].kind == 7 ? NULL : &b, now, &o);
        MS_CHECK_MSG((st & ~(uint32_t)(MS_ST_RATE_LIMITED | MS_ST_REAR_FADED)) == (MS_ST_SAFE | cases[i].bit),
                     "%s: status 0x%x",
                     cases[i].name, st);
        MS_CHECK_MSG(o.angle_rad[0][0] == last.angle_rad[0][0] && o.angle_rad[1][1] == last.angle_rad[1][1],
                     "%s: front did not hold", cases[i].name);
        /* At the limit itself the input is fine. */
        ms_steer_input g = input(MS_DEMAND_FRACTION, MS_Q29_ONE / 2, 10, MS_MAP_ACKERMANN, 0);
        now += p->step_us;
        g.demand_time_us = g.speed_time_us = now;
        if (cases[i].kind == 0) g.demand = MS_Q29_ONE;
        if (cases[i].kind == 3) g.speed_mps = p->speed_max_mps;
        if (cases[i].kind == 5) g.speed_time_us = now - p->speed_timeout_us;
        st = ms_steer_step(&s, &g, now, &o);
        MS_CHECK_MSG((st & MS_ST_SAFE) == 0, "%s: no recovery (0x%x)", cases[i].name, st);
        /* Several reasons at once are all reported. */
    }
    ms_steer_input m = input(MS_DEMAND_FRACTION, 2 * MS_Q29_ONE, 10, MS_MAP_ACKERMANN, 0);
    now += p->step_us;
    m.speed_valid = false;
    m.demand_time_us = now - 1000000u;
    st = ms_steer_step(&s, &m, now, &o);
    MS_CHECK_EQ_INT(st & ~(uint32_t)(MS_ST_RATE_LIMITED | MS_ST_REAR_FADED),
                    MS_ST_SAFE | MS_ST_DEMAND_TIMEOUT | MS_ST_DEMAND_RANGE | MS_ST_SPEED_MISSING);
}

/* Unsteered axles stay 0 and do not disturb the others' Ackermann rule. */
static void test_unsteered_axle(void)
{
    ms_steer_cfg c = fast_cfg(&ms_cfg_original);
    ms_steer_cfg u = c;
    u.axle[2].steered = false;
    u.axle[2].max_inner_rad = u.axle[2].max_outer_rad = 0;
    ms_steer s1, s2;
    MS_CHECK_EQ_INT(ms_steer_init(&s1, &c, &ms_steer_params_default), MS_STEER_OK);
    MS_CHECK_EQ_INT(ms_steer_init(&s2, &u, &ms_steer_params_default), MS_STEER_OK);
    uint32_t now = 0;
    for (int k = -50; k <= 50; k++) {
        ms_steer_output o1, o2;
        ms_q29_t f = (ms_q29_t)((int64_t)MS_Q29_ONE * k / 50);
        now += 10000;
        for (int mode = 0; mode < 2; mode++) {
            step_at(&s1, input(MS_DEMAND_FRACTION, f, 5, (ms_mapping)mode, 0), now, &o1);
            step_at(&s2, input(MS_DEMAND_FRACTION, f, 5, (ms_mapping)mode, 0), now, &o2);
            for (int a = 0; a < 4; a++)
                for (int w = 0; w < 2; w++)
                    MS_CHECK_EQ_INT(o2.angle_rad[a][w], a == 2 ? 0 : o1.angle_rad[a][w]);
        }
    }
    /* A vehicle whose first axle does not steer: the reference ("axle 1") is
     * the first steered axle. */
    ms_steer_cfg r = c;
    r.axle[0].steered = false;
    r.axle[0].max_inner_rad = r.axle[0].max_outer_rad = 0;
    MS_CHECK_EQ_INT(ms_steer_init(&s1, &r, &ms_steer_params_default), MS_STEER_OK);
    MS_CHECK_EQ_INT(ms_steer_ref_axle(&s1), 1);
    ms_steer_output o;
    step_at(&s1, input(MS_DEMAND_ANGLE, MS_Q29_MDEG(10000), 5, MS_MAP_ACKERMANN, 0), now += 10000, &o);
    MS_CHECK_EQ_INT(o.angle_rad[1][MS_LEFT], MS_Q29_MDEG(10000));
    MS_CHECK_EQ_INT(o.angle_rad[0][MS_LEFT], 0);
}

/* The range rule shared with the CAN node: same answer as the step's
 * DEMAND_RANGE / SPEED_RANGE bits, at and just beyond each limit. */
static void test_range_predicates(void)
{
    ms_steer s;
    MS_CHECK_EQ_INT(ms_steer_init(&s, &ms_cfg_original, &ms_steer_params_default), MS_STEER_OK);
    ms_q29_t mx = ms_cfg_original.axle[0].max_inner_rad < 0 ? -ms_cfg_original.axle[0].max_inner_rad
                                                            : ms_cfg_original.axle[0].max_inner_rad;
    const struct { ms_demand_kind kind; ms_q29_t d; bool ok; } dc[] = {
        { MS_DEMAND_FRACTION, MS_Q29_ONE, true }, { MS_DEMAND_FRACTION, -MS_Q29_ONE, true },
        { MS_DEMAND_FRACTION, MS_Q29_ONE + 1, false }, { MS_DEMAND_FRACTION, -MS_Q29_ONE - 1, false },
        { MS_DEMAND_ANGLE, mx, true }, { MS_DEMAND_ANGLE, -mx, true },
        { MS_DEMAND_ANGLE, mx + 1, false }, { MS_DEMAND_ANGLE, -mx - 1, false },
    };
    for (size_t i = 0; i < sizeof dc / sizeof dc[0]; i++) {
        MS_CHECK_EQ_INT(ms_steer_demand_in_range(&s, dc[i].kind, dc[i].d), dc[i].ok);
        ms_steer_input in = { dc[i].kind, dc[i].d, 0, true, 0, 0, MS_MAP_LINEAR };
        ms_steer_output out;
        uint32_t st = ms_steer_step(&s, &in, 0, &out);
        MS_CHECK_EQ_INT((st & MS_ST_DEMAND_RANGE) != 0, !dc[i].ok);
    }
    ms_q16_t vmax = ms_steer_params_default.speed_max_mps;
    MS_CHECK(ms_steer_speed_in_range(&s, vmax) && ms_steer_speed_in_range(&s, -vmax));
    MS_CHECK(!ms_steer_speed_in_range(&s, vmax + 1) && !ms_steer_speed_in_range(&s, -vmax - 1));
    MS_CHECK(!ms_steer_demand_in_range(NULL, MS_DEMAND_FRACTION, 0) && !ms_steer_speed_in_range(NULL, 0));
    MS_CHECK(!ms_steer_demand_in_range(&s, (ms_demand_kind)2, 0));
}

static void test_status_names(void)
{
    /* Every defined bit has its own name; anything else is "unknown". */
    int named = 0;
    for (int i = 0; i < 32; i++) {
        const char *n = ms_steer_status_bit_name(1u << i);
        if (strcmp(n, "unknown") == 0)
            continue;
        named++;
        for (int j = 0; j < i; j++)
            MS_CHECK(strcmp(n, ms_steer_status_bit_name(1u << j)) != 0);
    }
    MS_CHECK_EQ_INT(named, 9);
    MS_CHECK(strcmp(ms_steer_status_bit_name(MS_ST_SAFE | MS_ST_DEMAND_TIMEOUT), "unknown") == 0);
    MS_CHECK(strcmp(ms_steer_status_bit_name(MS_ST_SPEED_MISSING), "speed_missing") == 0);
}

int main(void)
{
    MS_RUN(test_init_and_params);
    MS_RUN(test_linear_mapping);
    MS_RUN(test_ackermann_consistency);
    MS_RUN(test_ackermann_accuracy);
    MS_RUN(test_mirror_symmetry);
    MS_RUN(test_limits_property);
    MS_RUN(test_aws_blend);
    MS_RUN(test_aws_no_jump_default_limits);
    MS_RUN(test_aws_strategies);
    MS_RUN(test_aws_strategy_no_jump);
    MS_RUN(test_timeout_and_safe_state);
    MS_RUN(test_unsteered_axle);
    MS_RUN(test_range_predicates);
    MS_RUN(test_status_names);
    return ms_test_finish();
}
