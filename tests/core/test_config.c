/* test_config.c - the steering configuration: the reference 8x8, the thesis
 * conversion, and every validation rule (code, axle, side and field name). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_config.h"
#include "ms_test.h"

#define Q29 536870912.0
#define PI 3.14159265358979323846

static double deg(ms_q29_t x) { return x / Q29 * 180.0 / PI; }

static void test_original_config(void)
{
    const ms_steer_cfg *c = &ms_cfg_original;
    ms_cfg_result r;
    MS_CHECK_EQ_INT(ms_config_validate(c, &r), MS_CFG_OK);
    MS_CHECK_EQ_INT(r.code, MS_CFG_OK);
    MS_CHECK_EQ_INT(c->n_axles, 4);
    const int32_t x[4] = { 2599, 988, -988, -2599 };  /* calibrated reference 8x8 */
    /* METHOD.md 1.1 converted to ISO 8855: fronts positive in a left turn. */
    const double in[4] = { 27, 13.7, -13.7, -27 }, out[4] = { 23, 8.39, -8.39, -23 };
    for (int a = 0; a < 4; a++) {
        MS_CHECK_EQ_INT(c->axle[a].x_mm, x[a]);
        MS_CHECK_EQ_INT(c->axle[a].track_mm, 2302);
        MS_CHECK(c->axle[a].steered);
        MS_CHECK_EQ_INT(c->axle[a].low_speed_only, a >= 2);
        MS_CHECK_NEAR(deg(c->axle[a].max_inner_rad), in[a], 1e-6);
        MS_CHECK_NEAR(deg(c->axle[a].max_outer_rad), out[a], 1e-6);
        for (int w = 0; w < 2; w++) {
            double mech = deg(c->axle[a].wheel[w].mech_limit_rad);
            /* Table 4.2 gene limits (30 deg axles 1/4, 15 deg axles 2/3) and the
             * lane-change study's 29 deg (L1) and 16 deg (L2) must fit. */
            MS_CHECK(mech >= ((a == 0 || a == 3) ? 30.0 : 16.0));
            double slew = c->axle[a].wheel[w].slew_limit_radps / 65536.0 * 180.0 / PI;
            MS_CHECK(slew >= 20.0 && slew <= 90.0);
        }
    }
}

/* Thesis-sign millidegrees, order L1..L4, R1..R4. */
static void test_thesis_conversion(void)
{
    ms_steer_cfg c = ms_cfg_original;
    const int32_t orig[8] = { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };
    ms_config_from_thesis_mdeg(&c, orig);
    MS_CHECK(memcmp(&c, &ms_cfg_original, sizeof c) == 0);  /* the constant is the table */
    int32_t back[8];
    ms_config_to_thesis_mdeg(&c, back);
    for (int i = 0; i < 8; i++)
        MS_CHECK_EQ_INT(back[i], orig[i]);

    /* Every corner of the GA's design space (Table 4.2) is a valid config. */
    const int32_t lim_a[8] = { -20000, -5000, 15000, 30000, -18000, -3000, 13000, 28000 };
    const int32_t lim_b[8] = { -30000, -15000, 5000, 20000, -28000, -13000, 3000, 18000 };
    for (int corner = 0; corner < 16; corner++) {
        int32_t g[8];
        for (int a = 0; a < 4; a++) {
            int big = (corner >> a) & 1;
            /* Inner at its limit, outer at the corresponding limit (always smaller). */
            g[a] = big ? (labs(lim_a[a]) > labs(lim_b[a]) ? lim_a[a] : lim_b[a])
                       : (labs(lim_a[a]) > labs(lim_b[a]) ? lim_b[a] : lim_a[a]);
            g[4 + a] = big ? (labs(lim_a[4 + a]) > labs(lim_b[4 + a]) ? lim_a[4 + a] : lim_b[4 + a])
                           : (labs(lim_a[4 + a]) > labs(lim_b[4 + a]) ? lim_b[4 + a] : lim_a[4 + a]);
        }
        ms_config_from_thesis_mdeg(&c, g);
        ms_cfg_result r;
        MS_CHECK_MSG(ms_config_validate(&c, &r) == MS_CFG_OK, "corner %d: %s at %s", corner,
                     ms_config_error_name(r.code), r.field);
    }
    /* The lane-change study's front maxima. */
    const int32_t dlc[8] = { -29000, -16000, 13700, 27000, -26500, -13600, 8390, 23000 };
    ms_config_from_thesis_mdeg(&c, dlc);
    MS_CHECK_EQ_INT(ms_config_validate(&c, NULL), MS_CFG_OK);
    MS_CHECK_NEAR(deg(c.axle[0].max_inner_rad), 29.0, 1e-6);
    MS_CHECK_NEAR(deg(c.axle[1].max_outer_rad), 13.6, 1e-6);
    /* Out-of-range thesis values saturate and are then rejected, never wrap. */
    int32_t bad[8] = { INT32_MIN, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };
    ms_config_from_thesis_mdeg(&c, bad);
    MS_CHECK(c.axle[0].max_inner_rad > 0);
    MS_CHECK_EQ_INT(ms_config_validate(&c, NULL), MS_CFG_E_BEYOND_MECH);
}

typedef struct {
    const char *name;
    void (*mutate)(ms_steer_cfg *c);
    ms_cfg_error code;
    int axle, side;
    const char *field;
} bad_case;

static void m_axles0(ms_steer_cfg *c) { c->n_axles = 0; }
static void m_axles7(ms_steer_cfg *c) { c->n_axles = 7; }
static void m_order_equal(ms_steer_cfg *c) { c->axle[2].x_mm = c->axle[1].x_mm; }
static void m_order_reversed(ms_steer_cfg *c) { c->axle[3].x_mm = 3000; }
static void m_track0(ms_steer_cfg *c) { c->axle[1].track_mm = 0; }
static void m_track_neg(ms_steer_cfg *c) { c->axle[3].track_mm = -2400; }
static void m_outer_gt(ms_steer_cfg *c) { c->axle[0].max_outer_rad = c->axle[0].max_inner_rad + 1; }
static void m_outer_gt_rear(ms_steer_cfg *c) { c->axle[3].max_outer_rad = c->axle[3].max_inner_rad - 1; }
static void m_sign(ms_steer_cfg *c) { c->axle[2].max_outer_rad = -c->axle[2].max_outer_rad; }
static void m_mech0(ms_steer_cfg *c) { c->axle[1].wheel[MS_RIGHT].mech_limit_rad = 0; }
static void m_mech_neg(ms_steer_cfg *c) { c->axle[0].wheel[MS_LEFT].mech_limit_rad = -MS_Q29_MDEG(30000); }
static void m_mech_big(ms_steer_cfg *c) { c->axle[3].wheel[MS_LEFT].mech_limit_rad = MS_Q29_PI_2_DOWN + 1; }
static void m_beyond_left(ms_steer_cfg *c) { c->axle[0].wheel[MS_LEFT].mech_limit_rad = c->axle[0].max_inner_rad - 1; }
static void m_beyond_right(ms_steer_cfg *c) { c->axle[2].wheel[MS_RIGHT].mech_limit_rad = MS_Q29_MDEG(13000); }
static void m_slew0(ms_steer_cfg *c) { c->axle[2].wheel[MS_LEFT].slew_limit_radps = 0; }
static void m_slew_neg(ms_steer_cfg *c) { c->axle[1].wheel[MS_RIGHT].slew_limit_radps = -5; }
static void m_unsteered_inner(ms_steer_cfg *c) { c->axle[1].steered = false; c->axle[1].max_outer_rad = 0; }
static void m_unsteered_outer(ms_steer_cfg *c) { c->axle[1].steered = false; c->axle[1].max_inner_rad = 0; }
static void m_none_steered(ms_steer_cfg *c)
{
    for (int a = 0; a < 4; a++) {
        c->axle[a].steered = false;
        c->axle[a].max_inner_rad = c->axle[a].max_outer_rad = 0;
    }
}
static void m_small_inner(ms_steer_cfg *c) { c->axle[1].max_inner_rad = c->axle[1].max_outer_rad = MS_Q29_MDEG(90); }
static void m_small_outer(ms_steer_cfg *c) { c->axle[3].max_outer_rad = -MS_Q29_MDEG(99); }
static void m_zero_outer(ms_steer_cfg *c) { c->axle[0].max_outer_rad = 0; }

static void test_validation_cases(void)
{
    static const bad_case cases[] = {
        { "axle count 0", m_axles0, MS_CFG_E_AXLE_COUNT, 0, 0, "n_axles" },
        { "axle count 7", m_axles7, MS_CFG_E_AXLE_COUNT, 0, 0, "n_axles" },
        { "axle order equal x", m_order_equal, MS_CFG_E_AXLE_ORDER, 2, 0, "axle[2].x_mm" },
        { "axle order reversed", m_order_reversed, MS_CFG_E_AXLE_ORDER, 3, 0, "axle[3].x_mm" },
        { "zero track", m_track0, MS_CFG_E_TRACK, 1, 0, "axle[1].track_mm" },
        { "negative track", m_track_neg, MS_CFG_E_TRACK, 3, 0, "axle[3].track_mm" },
        { "outer > inner", m_outer_gt, MS_CFG_E_OUTER_GT_INNER, 0, 1, "axle[0].max_outer_rad" },
        { "outer > inner rear", m_outer_gt_rear, MS_CFG_E_OUTER_GT_INNER, 3, 1, "axle[3].max_outer_rad" },
        { "sign mismatch", m_sign, MS_CFG_E_SIGN, 2, 1, "axle[2].max_outer_rad" },
        { "mech 0", m_mech0, MS_CFG_E_MECH_LIMIT, 1, 1, "axle[1].wheel[1].mech_limit_rad" },
        { "mech negative", m_mech_neg, MS_CFG_E_MECH_LIMIT, 0, 0, "axle[0].wheel[0].mech_limit_rad" },
        { "mech > pi/2", m_mech_big, MS_CFG_E_MECH_LIMIT, 3, 0, "axle[3].wheel[0].mech_limit_rad" },
        { "beyond mech left", m_beyond_left, MS_CFG_E_BEYOND_MECH, 0, 0, "axle[0].max_inner_rad" },
        { "beyond mech right", m_beyond_right, MS_CFG_E_BEYOND_MECH, 2, 1, "axle[2].max_inner_rad" },
        { "slew 0", m_slew0, MS_CFG_E_SLEW_LIMIT, 2, 0, "axle[2].wheel[0].slew_limit_radps" },
        { "slew negative", m_slew_neg, MS_CFG_E_SLEW_LIMIT, 1, 1, "axle[1].wheel[1].slew_limit_radps" },
        { "unsteered inner", m_unsteered_inner, MS_CFG_E_UNSTEERED_ANGLE, 1, 0, "axle[1].max_inner_rad" },
        { "unsteered outer", m_unsteered_outer, MS_CFG_E_UNSTEERED_ANGLE, 1, 1, "axle[1].max_outer_rad" },
        { "no steered axle", m_none_steered, MS_CFG_E_NO_STEERED_AXLE, 0, 0, "axle[].steered" },
        { "inner too small", m_small_inner, MS_CFG_E_MAX_TOO_SMALL, 1, 0, "axle[1].max_inner_rad" },
        { "outer too small", m_small_outer, MS_CFG_E_MAX_TOO_SMALL, 3, 1, "axle[3].max_outer_rad" },
        { "outer zero", m_zero_outer, MS_CFG_E_MAX_TOO_SMALL, 0, 1, "axle[0].max_outer_rad" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const bad_case *k = &cases[i];
        ms_steer_cfg c = ms_cfg_original;
        k->mutate(&c);
        ms_cfg_result r = { MS_CFG_OK, 99, 99, NULL };
        ms_cfg_error e = ms_config_validate(&c, &r);
        MS_CHECK_MSG(e == k->code, "%s: code %d (%s), expected %d", k->name, e, ms_config_error_name(e), k->code);
        MS_CHECK_MSG(r.code == e, "%s: res.code %d != %d", k->name, r.code, e);
        MS_CHECK_MSG(r.axle == k->axle && r.side == k->side, "%s: axle %d side %d, expected %d %d", k->name,
                     r.axle, r.side, k->axle, k->side);
        MS_CHECK_MSG(r.field && strcmp(r.field, k->field) == 0, "%s: field '%s', expected '%s'", k->name,
                     r.field ? r.field : "(null)", k->field);
        MS_CHECK_EQ_INT(ms_config_validate(&c, NULL), k->code);  /* res is optional */
    }
    /* Every error code is covered by a case above (besides OK and NULL). */
    for (int code = MS_CFG_E_AXLE_COUNT; code <= MS_CFG_E_MAX_TOO_SMALL; code++) {
        int seen = 0;
        for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
            seen |= cases[i].code == (ms_cfg_error)code;
        MS_CHECK_MSG(seen, "error code %d has no test case", code);
    }
    ms_cfg_result r;
    MS_CHECK_EQ_INT(ms_config_validate(NULL, &r), MS_CFG_E_NULL);
    MS_CHECK(strcmp(r.field, "cfg") == 0);
}

static void test_valid_variants(void)
{
    /* Unsteered axles ignore their wheel limits; 1 and 6 axles are fine;
     * outer == inner (parallel steer) is fine. */
    ms_steer_cfg c = ms_cfg_original;
    c.axle[1].steered = false;
    c.axle[1].max_inner_rad = c.axle[1].max_outer_rad = 0;
    c.axle[1].wheel[0].mech_limit_rad = 0;
    c.axle[1].wheel[1].slew_limit_radps = 0;
    MS_CHECK_EQ_INT(ms_config_validate(&c, NULL), MS_CFG_OK);
    c = ms_cfg_original;
    c.n_axles = 1;
    MS_CHECK_EQ_INT(ms_config_validate(&c, NULL), MS_CFG_OK);
    c = ms_cfg_original;
    c.n_axles = 6;
    c.axle[4] = c.axle[3];
    c.axle[4].x_mm = -4000;
    c.axle[5] = c.axle[3];
    c.axle[5].x_mm = -5500;
    MS_CHECK_EQ_INT(ms_config_validate(&c, NULL), MS_CFG_OK);
    c = ms_cfg_original;
    c.axle[0].max_outer_rad = c.axle[0].max_inner_rad;
    c.axle[0].wheel[0].mech_limit_rad = c.axle[0].max_inner_rad;  /* exactly at the limit */
    MS_CHECK_EQ_INT(ms_config_validate(&c, NULL), MS_CFG_OK);
}

static void test_error_names(void)
{
    for (int a = MS_CFG_OK; a <= MS_CFG_E_NULL; a++) {
        const char *na = ms_config_error_name((ms_cfg_error)a);
        MS_CHECK(na && na[0]);
        if (!na)
            continue;
        MS_CHECK(strcmp(na, "unknown error") != 0);
        for (int b = a + 1; b <= MS_CFG_E_NULL; b++)
            MS_CHECK_MSG(strcmp(na, ms_config_error_name((ms_cfg_error)b)) != 0, "codes %d and %d share a name", a, b);
    }
}

int main(void)
{
    MS_RUN(test_original_config);
    MS_RUN(test_thesis_conversion);
    MS_RUN(test_validation_cases);
    MS_RUN(test_valid_variants);
    MS_RUN(test_error_names);
    return ms_test_finish();
}
