/* ms_config.c - validation of a steering configuration, the reference 8x8. */
#include "ms_config.h"

#include "ms_text.h"

/* Static field names, so a validation result can point at the bad field
 * without any formatting (no I/O in core/). */
#define MS_AXLE_FIELDS_(i) {                                 \
    MS_TEXT("axle[" #i "].x_mm"),                            \
    MS_TEXT("axle[" #i "].track_mm"),                        \
    MS_TEXT("axle[" #i "].max_inner_rad"),                   \
    MS_TEXT("axle[" #i "].max_outer_rad"),                   \
    MS_TEXT("axle[" #i "].wheel[0].mech_limit_rad"),         \
    MS_TEXT("axle[" #i "].wheel[1].mech_limit_rad"),         \
    MS_TEXT("axle[" #i "].wheel[0].slew_limit_radps"),       \
    MS_TEXT("axle[" #i "].wheel[1].slew_limit_radps"),       \
}
enum { F_X, F_TRACK, F_INNER, F_OUTER, F_MECH, F_SLEW = F_MECH + 2, F_N = F_SLEW + 2 };
static const char *const field_names[MS_MAX_AXLES][F_N] = {
    MS_AXLE_FIELDS_(0), MS_AXLE_FIELDS_(1), MS_AXLE_FIELDS_(2),
    MS_AXLE_FIELDS_(3), MS_AXLE_FIELDS_(4), MS_AXLE_FIELDS_(5),
};
_Static_assert(MS_MAX_AXLES == 6, "field_names has one row per axle");

static ms_cfg_error fail(ms_cfg_result *res, ms_cfg_error code, unsigned axle, unsigned side,
                         const char *field)
{
    if (res) {
        res->code = code;
        res->axle = (uint8_t)axle;
        res->side = (uint8_t)side;
        res->field = field;
    }
    return code;
}

static int64_t mag(int32_t v) { return v < 0 ? -(int64_t)v : (int64_t)v; }

ms_cfg_error ms_config_validate(const ms_steer_cfg *cfg, ms_cfg_result *res)
{
    if (!cfg)
        return fail(res, MS_CFG_E_NULL, 0, 0, MS_TEXT("cfg"));
    if (cfg->n_axles < 1 || cfg->n_axles > MS_MAX_AXLES)
        return fail(res, MS_CFG_E_AXLE_COUNT, 0, 0, MS_TEXT("n_axles"));
    const int64_t min_max = MS_Q29_MDEG(MS_CFG_MIN_MAX_MDEG);
    unsigned n_steered = 0;
    for (unsigned a = 0; a < cfg->n_axles; a++) {
        const ms_axle_cfg *ax = &cfg->axle[a];
        const char *const *fn = field_names[a];
        if (a > 0 && ax->x_mm >= cfg->axle[a - 1].x_mm)
            return fail(res, MS_CFG_E_AXLE_ORDER, a, 0, fn[F_X]);
        if (ax->track_mm <= 0)
            return fail(res, MS_CFG_E_TRACK, a, 0, fn[F_TRACK]);
        if (!ax->steered) {
            if (ax->max_inner_rad != 0)
                return fail(res, MS_CFG_E_UNSTEERED_ANGLE, a, MS_LEFT, fn[F_INNER]);
            if (ax->max_outer_rad != 0)
                return fail(res, MS_CFG_E_UNSTEERED_ANGLE, a, MS_RIGHT, fn[F_OUTER]);
            continue;
        }
        n_steered++;
        for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++) {
            ms_q29_t m = ax->wheel[w].mech_limit_rad;
            if (m <= 0 || m > MS_Q29_PI_2_DOWN)  /* a stop at pi/2 still fits the bus */
                return fail(res, MS_CFG_E_MECH_LIMIT, a, w, fn[F_MECH + w]);
            if (ax->wheel[w].slew_limit_radps <= 0)
                return fail(res, MS_CFG_E_SLEW_LIMIT, a, w, fn[F_SLEW + w]);
        }
        ms_q29_t in = ax->max_inner_rad, out = ax->max_outer_rad;
        if ((in < 0 && out > 0) || (in > 0 && out < 0))
            return fail(res, MS_CFG_E_SIGN, a, MS_RIGHT, fn[F_OUTER]);
        if (mag(in) < min_max)
            return fail(res, MS_CFG_E_MAX_TOO_SMALL, a, MS_LEFT, fn[F_INNER]);
        if (mag(out) < min_max)
            return fail(res, MS_CFG_E_MAX_TOO_SMALL, a, MS_RIGHT, fn[F_OUTER]);
        if (mag(out) > mag(in))
            return fail(res, MS_CFG_E_OUTER_GT_INNER, a, MS_RIGHT, fn[F_OUTER]);
        /* Each wheel is the inner one in one of the two turn directions, so
         * the inner maximum must fit both wheels' mechanical limits. */
        for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++)
            if (mag(in) > ax->wheel[w].mech_limit_rad)
                return fail(res, MS_CFG_E_BEYOND_MECH, a, w, fn[F_INNER]);
    }
    if (n_steered == 0)
        return fail(res, MS_CFG_E_NO_STEERED_AXLE, 0, 0, MS_TEXT("axle[].steered"));
    return fail(res, MS_CFG_OK, 0, 0, "");
}

const char *ms_config_error_name(ms_cfg_error code)
{
    switch (code) {
    case MS_CFG_OK: return MS_TEXT("ok");
    case MS_CFG_E_AXLE_COUNT: return MS_TEXT("axle count outside 1..6");
    case MS_CFG_E_AXLE_ORDER: return MS_TEXT("axles not strictly front to rear (x_mm must decrease)");
    case MS_CFG_E_TRACK: return MS_TEXT("track width not positive");
    case MS_CFG_E_OUTER_GT_INNER: return MS_TEXT("outer maximum larger than inner maximum");
    case MS_CFG_E_SIGN: return MS_TEXT("inner and outer maxima of different signs");
    case MS_CFG_E_MECH_LIMIT: return MS_TEXT("mechanical limit not in (0, pi/2]");
    case MS_CFG_E_BEYOND_MECH: return MS_TEXT("maximum angle beyond the mechanical limit");
    case MS_CFG_E_SLEW_LIMIT: return MS_TEXT("slew-rate limit not positive");
    case MS_CFG_E_UNSTEERED_ANGLE: return MS_TEXT("unsteered axle with a non-zero maximum");
    case MS_CFG_E_NO_STEERED_AXLE: return MS_TEXT("no steered axle");
    case MS_CFG_E_MAX_TOO_SMALL: return MS_TEXT("steered axle with a maximum below 0.1 deg");
    case MS_CFG_E_NULL: return MS_TEXT("configuration missing (NULL)");
    }
    return MS_TEXT("unknown error");
}

/* Limits of the reference 8x8 (docs/steering.md, "Default limits"):
 * mechanical stops 32 deg on axles 1/4 and 18 deg on axles 2/3 admit the
 * gene limits of METHOD.md Table 4.2 (30 / 15 deg) and the lane-change
 * study's 29 deg (L1) and 16 deg (L2) with 2 deg of margin; every wheel's
 * hydraulic actuator slews at 40 deg/s (the steady turn needs about 4 deg/s,
 * the 80 km/h lane change about 25 deg/s at the front inner wheel). */
#define DEG_S_Q16(mdeg_per_s) ((ms_q16_t)((MS_Q29_MDEG(mdeg_per_s) + 4096) / 8192))
#define REF_WHEEL(mech_mdeg) { .mech_limit_rad = MS_Q29_MDEG(mech_mdeg), .slew_limit_radps = DEG_S_Q16(40000) }
#define REF_AXLE(x, inner_mdeg, outer_mdeg, mech_mdeg, lso) \
    { .x_mm = (x), .track_mm = 2302, .steered = true, .low_speed_only = (lso), \
      .max_inner_rad = MS_Q29_MDEG(inner_mdeg), .max_outer_rad = MS_Q29_MDEG(outer_mdeg), \
      .wheel = { [MS_LEFT] = REF_WHEEL(mech_mdeg), [MS_RIGHT] = REF_WHEEL(mech_mdeg) } }

/* Geometry: the calibrated reference 8x8 (core/model/ms_vehicle_ref.c, rounded to
 * the mm; tests/model/test_refgeom.c keeps the two equal).
 * METHOD.md 1.1 in ISO signs (the thesis's front axles are negative for a
 * left turn; here they are positive and the counter-steering rear negative). */
const ms_steer_cfg ms_cfg_original = {
    .n_axles = 4,
    .axle = {
        REF_AXLE(+2599, 27000, 23000, 32000, false),
        REF_AXLE(+988, 13700, 8390, 18000, false),
        REF_AXLE(-988, -13700, -8390, 18000, true),
        REF_AXLE(-2599, -27000, -23000, 32000, true),
    },
};

void ms_config_from_thesis_mdeg(ms_steer_cfg *cfg, const int32_t *thesis_mdeg)
{
    unsigned n = cfg->n_axles <= MS_MAX_AXLES ? cfg->n_axles : MS_MAX_AXLES;
    for (unsigned a = 0; a < n; a++) {
        /* The single place of the thesis -> ISO 8855 sign conversion.  Values
         * outside +-229 deg saturate; validation then rejects them. */
        int32_t l = thesis_mdeg[a], r = thesis_mdeg[n + a];
        cfg->axle[a].max_inner_rad = ms_q29_from_mdeg(l == INT32_MIN ? INT32_MAX : -l, 0);
        cfg->axle[a].max_outer_rad = ms_q29_from_mdeg(r == INT32_MIN ? INT32_MAX : -r, 0);
    }
}

void ms_config_to_thesis_mdeg(const ms_steer_cfg *cfg, int32_t *thesis_mdeg)
{
    unsigned n = cfg->n_axles <= MS_MAX_AXLES ? cfg->n_axles : MS_MAX_AXLES;
    for (unsigned a = 0; a < n; a++) {
        thesis_mdeg[a] = -ms_q29_to_mdeg(cfg->axle[a].max_inner_rad);
        thesis_mdeg[n + a] = -ms_q29_to_mdeg(cfg->axle[a].max_outer_rad);
    }
}
