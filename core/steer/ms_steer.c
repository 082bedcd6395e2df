/* ms_steer.c - the fixed-point steering core (see ms_steer.h, docs/steering.md).
 *
 * Every wheel target is first computed for a LEFT turn of magnitude |demand|
 * and mirrored at the end for a right turn (left wheel <- -outer, right wheel
 * <- -inner).  All roundings are symmetric, so a right turn mirrors a left
 * turn bit for bit.  Integer only (-mgeneral-regs-only -ffreestanding).
 */
#include "ms_steer.h"

#include <stddef.h>

#include "ms_text.h"

/* 10 ms step: the CAN node's default period.  AWS fade 20 -> 40 km/h with
 * 3 km/h of hysteresis: the 10 km/h steady turn keeps all axles, the 80 km/h
 * lane change runs with the rear axles at 0.  Timeouts of 5 periods ride out
 * four lost frames.  speed_max 120 km/h: top speed 100 km/h plus margin. */
const ms_steer_params ms_steer_params_default = {
    .step_us = 10000u,
    .demand_timeout_us = 50000u,
    .speed_timeout_us = 50000u,
    .speed_max_mps = MS_Q16_KMH_MILLI(120000),
    .aws_fade_start_mps = MS_Q16_KMH_MILLI(20000),
    .aws_fade_end_mps = MS_Q16_KMH_MILLI(40000),
    .aws_hysteresis_mps = MS_Q16_KMH_MILLI(3000),
    .aws_strategy = MS_AWS_FADE,
    .aws_inphase_start_mps = 0,
    .aws_inphase_end_mps = 0,
    .aws_inphase_gain = 0,
};

/* Counter- to in-phase: the default fade, then in phase from 40 to 60 km/h to
 * a quarter of the counter-phase angle (docs/steering.md gives the reasons). */
const ms_steer_params ms_steer_params_phase = {
    .step_us = 10000u,
    .demand_timeout_us = 50000u,
    .speed_timeout_us = 50000u,
    .speed_max_mps = MS_Q16_KMH_MILLI(120000),
    .aws_fade_start_mps = MS_Q16_KMH_MILLI(20000),
    .aws_fade_end_mps = MS_Q16_KMH_MILLI(40000),
    .aws_hysteresis_mps = MS_Q16_KMH_MILLI(3000),
    .aws_strategy = MS_AWS_PHASE,
    .aws_inphase_start_mps = MS_Q16_KMH_MILLI(40000),
    .aws_inphase_end_mps = MS_Q16_KMH_MILLI(60000),
    .aws_inphase_gain = MS_Q29_ONE / 4,
};

/* Locked: the defaults, the rear axles never steer. */
const ms_steer_params ms_steer_params_locked = {
    .step_us = 10000u,
    .demand_timeout_us = 50000u,
    .speed_timeout_us = 50000u,
    .speed_max_mps = MS_Q16_KMH_MILLI(120000),
    .aws_fade_start_mps = MS_Q16_KMH_MILLI(20000),
    .aws_fade_end_mps = MS_Q16_KMH_MILLI(40000),
    .aws_hysteresis_mps = MS_Q16_KMH_MILLI(3000),
    .aws_strategy = MS_AWS_LOCKED,
    .aws_inphase_start_mps = 0,
    .aws_inphase_end_mps = 0,
    .aws_inphase_gain = 0,
};

static ms_steer_init_result params_fail(const char **field, const char *name)
{
    if (field)
        *field = name;
    return MS_STEER_E_PARAMS;
}

ms_steer_init_result ms_steer_params_validate(const ms_steer_params *par, const char **field)
{
    if (!par)
        return params_fail(field, MS_TEXT("params"));
    if (par->step_us < 1u || par->step_us > 1000000u)
        return params_fail(field, MS_TEXT("step_us"));
    if (par->demand_timeout_us < par->step_us || par->demand_timeout_us > (uint32_t)INT32_MAX)
        return params_fail(field, MS_TEXT("demand_timeout_us"));
    if (par->speed_timeout_us < par->step_us || par->speed_timeout_us > (uint32_t)INT32_MAX)
        return params_fail(field, MS_TEXT("speed_timeout_us"));
    if (par->speed_max_mps <= 0)
        return params_fail(field, MS_TEXT("speed_max_mps"));
    if (par->aws_hysteresis_mps < 0 || par->aws_hysteresis_mps > par->aws_fade_start_mps)
        return params_fail(field, MS_TEXT("aws_hysteresis_mps"));
    if (par->aws_fade_end_mps <= par->aws_fade_start_mps)
        return params_fail(field, MS_TEXT("aws_fade_end_mps"));
    if ((unsigned)par->aws_strategy > (unsigned)MS_AWS_LOCKED)
        return params_fail(field, MS_TEXT("aws_strategy"));
    if (par->aws_strategy == MS_AWS_PHASE) {
        if (par->aws_inphase_start_mps < par->aws_fade_end_mps)
            return params_fail(field, MS_TEXT("aws_inphase_start_mps"));
        if (par->aws_inphase_end_mps <= par->aws_inphase_start_mps)
            return params_fail(field, MS_TEXT("aws_inphase_end_mps"));
        if (par->aws_inphase_gain <= 0 || par->aws_inphase_gain > MS_Q29_ONE)
            return params_fail(field, MS_TEXT("aws_inphase_gain"));
    }
    if (field)
        *field = "";
    return MS_STEER_OK;
}

void ms_steer_ackermann_consts(const ms_steer *s, unsigned axle, ms_q29_t *sprod, ms_q29_t *sdiff)
{
    const bool ok = axle < s->cfg_.n_axles && s->cfg_.axle[axle].steered;
    *sprod = ok ? s->ack_sprod_q29_[axle] : 0;
    *sdiff = ok ? s->ack_sdiff_q29_[axle] : 0;
}

const char *ms_steer_status_bit_name(uint32_t bit)
{
    switch (bit) {
    case MS_ST_SAFE: return MS_TEXT("safe");
    case MS_ST_DEMAND_TIMEOUT: return MS_TEXT("demand_timeout");
    case MS_ST_DEMAND_RANGE: return MS_TEXT("demand_range");
    case MS_ST_SPEED_MISSING: return MS_TEXT("speed_missing");
    case MS_ST_SPEED_RANGE: return MS_TEXT("speed_range");
    case MS_ST_SATURATED: return MS_TEXT("saturated");
    case MS_ST_RATE_LIMITED: return MS_TEXT("rate_limited");
    case MS_ST_REAR_FADED: return MS_TEXT("rear_faded");
    case MS_ST_BAD_INPUT: return MS_TEXT("bad_input");
    default: return MS_TEXT("unknown");
    }
}

static int32_t abs32(int32_t v) { return v < 0 ? -v : v; }  /* callers: |v| < 2^31 */

ms_steer_init_result ms_steer_init(ms_steer *s, const ms_steer_cfg *cfg, const ms_steer_params *par)
{
    if (!s || ms_config_validate(cfg, NULL) != MS_CFG_OK)
        return MS_STEER_E_CONFIG;
    if (ms_steer_params_validate(par, NULL) != MS_STEER_OK)
        return MS_STEER_E_PARAMS;
    /* Work on a local copy: a failed init leaves *s untouched. */
    ms_steer t = { 0 };
    t.cfg_ = *cfg;
    t.par_ = *par;
    t.ref_axle_ = 0;
    bool found = false;
    for (unsigned a = 0; a < cfg->n_axles; a++) {
        const ms_axle_cfg *ax = &cfg->axle[a];
        if (!ax->steered)
            continue;
        if (!found) {
            t.ref_axle_ = (uint8_t)a;
            found = true;
        }
        if (ax->low_speed_only)
            t.has_low_speed_axle_ = true;
        int32_t i = abs32(ax->max_inner_rad), o = abs32(ax->max_outer_rad);
        ms_q29_t si = ms_fx_sin(i), so = ms_fx_sin(o);
        t.ack_sprod_q29_[a] = ms_q29_mul_sat(si, so, NULL);
        t.ack_sdiff_q29_[a] = ms_fx_sin(i - o);
        for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++) {
            /* rad/s (Q16) * us -> rad per step (Q29), rounded down so the
             * limit is never exceeded: slew * step * 2^13 / 1e6.
             * slew * step < 2^31 * 2^20; times 1024 < 2^61. */
            int64_t q = (int64_t)ax->wheel[w].slew_limit_radps * par->step_us;
            int64_t d = q * 1024 / 125000;
            if (d < 1)
                return MS_STEER_E_PARAMS;
            t.slew_step_q29_[a][w] = ms_sat_i32(d, NULL);
        }
    }
    *s = t;
    ms_steer_reset(s);
    return MS_STEER_OK;
}

/* Rising-speed authority curve with thresholds lo..hi: 1 below lo, 0 above hi,
 * linear in between (Q29). */
static ms_q29_t ramp_down(ms_q16_t v, ms_q16_t lo, ms_q16_t hi)
{
    if (v <= lo)
        return MS_Q29_ONE;
    if (v >= hi)
        return 0;
    ms_q29_t r;
    (void)ms_q29_div(hi - v, hi - lo, &r);  /* in (0, 1): never saturates */
    return r;
}

/* The strategy's authority curve at |speed| v (Q15.16) with every threshold
 * lowered by shift (0: the rising branch; the hysteresis: the falling one),
 * Q2.29, continuous and non-increasing in v.  Validation keeps every
 * threshold >= shift, so no subtraction leaves the format. */
static ms_q29_t schedule(const ms_steer_params *p, ms_q16_t v, ms_q16_t shift)
{
    if (p->aws_strategy == MS_AWS_LOCKED)
        return 0;
    if (p->aws_strategy == MS_AWS_PHASE && v > p->aws_inphase_start_mps - shift) {
        /* in phase: 0 at the start, -gain from the end on (the fade has ended: start >= fade_end) */
        const ms_q16_t lo = p->aws_inphase_start_mps - shift, hi = p->aws_inphase_end_mps - shift;
        if (v >= hi)
            return -p->aws_inphase_gain;
        ms_q29_t r;
        (void)ms_q29_div(v - lo, hi - lo, &r);  /* in (0, 1): never saturates */
        return -ms_q29_mul_sat(r, p->aws_inphase_gain, NULL);
    }
    return ramp_down(v, p->aws_fade_start_mps - shift, p->aws_fade_end_mps - shift);
}

void ms_steer_reset(ms_steer *s)
{
    for (unsigned a = 0; a < MS_MAX_AXLES; a++)
        for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++)
            s->angle_rad_[a][w] = 0;
    s->rear_authority_ = schedule(&s->par_, 0, 0);  /* 1 (0 when locked); the first valid speed sets it */
}

/* Speed-dependent authority of the low-speed-only axles: a play (backlash)
 * operator between the rising curve and the falling one (the same curve with
 * every threshold lowered by the hysteresis).  The authority only moves when
 * one of the curves pushes it, so it is a continuous function of the speed
 * history: no jump when the speed reverses inside a band, none where the
 * schedule changes from one piece to the next. */
static void update_authority(ms_steer *s, ms_q16_t speed)
{
    const ms_steer_params *p = &s->par_;
    ms_q16_t v = speed < 0 ? -speed : speed;  /* |speed| <= speed_max: no overflow */
    ms_q29_t upper = schedule(p, v, 0);
    ms_q29_t lower = schedule(p, v, p->aws_hysteresis_mps);
    ms_q29_t a = s->rear_authority_;
    if (a > upper)
        a = upper;
    else if (a < lower)
        a = lower;
    s->rear_authority_ = a;
}

/* Outer-wheel angle of axle ax for an inner angle d (any sign), METHOD.md
 * eq. 5.4 with l from eq. 5.5, in the form
 *   tan(delta_o) = sin(d) sprod / (cos(d) sprod + sin(d) sdiff)
 * (eq. 5.4 is tan(delta_o) = sin(d) / (cos(d) + k sin(d)) with
 * k = w / l = sdiff / sprod; multiply through by sprod):
 * no cotangent, no division, no singularity at d = 0 or small maxima. */
static ms_q29_t ackermann_outer(const ms_steer *s, unsigned ax, ms_q29_t d)
{
    ms_q29_t m = abs32(d);
    ms_q29_t sn, cs;
    ms_fx_sincos(m, &sn, &cs);
    int64_t y = (int64_t)sn * s->ack_sprod_q29_[ax];
    int64_t x = (int64_t)cs * s->ack_sprod_q29_[ax] + (int64_t)sn * s->ack_sdiff_q29_[ax];
    ms_q29_t o = ms_fx_atan2_i64(y, x);
    return d < 0 ? -o : o;
}

bool ms_steer_demand_in_range(const ms_steer *s, ms_demand_kind kind, ms_q29_t demand)
{
    if (!s || (unsigned)kind > (unsigned)MS_DEMAND_ANGLE)
        return false;
    int32_t lim = kind == MS_DEMAND_FRACTION ? MS_Q29_ONE : abs32(s->cfg_.axle[s->ref_axle_].max_inner_rad);
    return demand >= -lim && demand <= lim;
}

bool ms_steer_speed_in_range(const ms_steer *s, ms_q16_t speed_mps)
{
    return s && speed_mps >= -s->par_.speed_max_mps && speed_mps <= s->par_.speed_max_mps;
}

uint32_t ms_steer_step(ms_steer *s, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out)
{
    if (!s || !out)
        return MS_ST_BAD_INPUT | MS_ST_SAFE;
    const bool demand_fresh = in && ms_steer_fresh(now_us, in->demand_time_us, s->par_.demand_timeout_us);
    const bool speed_fresh = in && ms_steer_fresh(now_us, in->speed_time_us, s->par_.speed_timeout_us);
    return ms_steer_step_fresh(s, in, demand_fresh, speed_fresh, out);
}

uint32_t ms_steer_step_fresh(ms_steer *s, const ms_steer_input *in, bool demand_fresh, bool speed_fresh,
                             ms_steer_output *out)
{
    if (!s || !out)
        return MS_ST_BAD_INPUT | MS_ST_SAFE;
    const ms_steer_cfg *cfg = &s->cfg_;
    const unsigned ref = s->ref_axle_;
    uint32_t st = 0;

    if (!in || (unsigned)in->mapping > (unsigned)MS_MAP_ACKERMANN ||
        (unsigned)in->demand_kind > (unsigned)MS_DEMAND_ANGLE) {
        st |= MS_ST_BAD_INPUT;
    } else {
        if (!demand_fresh)
            st |= MS_ST_DEMAND_TIMEOUT;
        if (!ms_steer_demand_in_range(s, in->demand_kind, in->demand))
            st |= MS_ST_DEMAND_RANGE;
        if (!in->speed_valid || !speed_fresh)
            st |= MS_ST_SPEED_MISSING;
        else if (!ms_steer_speed_in_range(s, in->speed_mps))
            st |= MS_ST_SPEED_RANGE;
    }
    if (st)
        st |= MS_ST_SAFE;

    ms_q29_t target[MS_MAX_AXLES][MS_WHEELS_PER_AXLE] = { { 0 } };
    if (!(st & MS_ST_SAFE)) {
        update_authority(s, in->speed_mps);
        const ms_q29_t auth = s->rear_authority_;
        /* Left-turn magnitude f in [0, 1] and the direction. */
        bool right = in->demand < 0;
        ms_q29_t f;
        ms_q29_t ref_inner_exact = 0;  /* axle 1's inner angle when demanded directly */
        if (in->demand_kind == MS_DEMAND_FRACTION) {
            f = abs32(in->demand);
        } else {
            /* The demand is axle 1's inner angle: positive = left for a front
             * reference axle.  Its sign relative to the axle's left-turn maximum
             * gives the direction. */
            ms_q29_t mx = cfg->axle[ref].max_inner_rad;
            right = (in->demand < 0) != (mx < 0) && in->demand != 0;
            (void)ms_q29_div(abs32(in->demand), abs32(mx), &f);  /* <= 1 after the range check */
            ref_inner_exact = right ? -in->demand : in->demand;  /* left-turn frame */
        }
        for (unsigned a = 0; a < cfg->n_axles; a++) {
            const ms_axle_cfg *ax = &cfg->axle[a];
            if (!ax->steered)
                continue;  /* unsteered axles: both wheels 0 */
            ms_q29_t inner = ms_q29_mul_sat(f, ax->max_inner_rad, NULL);
            if (a == ref && in->demand_kind == MS_DEMAND_ANGLE)
                inner = ref_inner_exact;
            ms_q29_t outer;
            if (in->mapping == MS_MAP_LINEAR) {
                outer = ms_q29_mul_sat(f, ax->max_outer_rad, NULL);
                if (ax->low_speed_only) {
                    inner = ms_q29_mul_sat(inner, auth, NULL);
                    outer = ms_q29_mul_sat(outer, auth, NULL);
                }
            } else {
                /* Axle 2 and the rear axles: inner by the ratio of maximum inner
                 * angles (= f times their own maximum), faded by the AWS authority,
                 * then the outer wheel by Ackermann from the faded inner angle, so
                 * every axle stays internally Ackermann at any authority. */
                if (ax->low_speed_only)
                    inner = ms_q29_mul_sat(inner, auth, NULL);
                outer = ackermann_outer(s, a, inner);
            }
            if (right) {
                target[a][MS_LEFT] = -outer;
                target[a][MS_RIGHT] = -inner;
            } else {
                target[a][MS_LEFT] = inner;
                target[a][MS_RIGHT] = outer;
            }
        }
    } else {
        /* Safe state: wheels of the axles that steer at every speed hold their
         * last command; the low-speed-only axles return to 0 (at their rate). */
        for (unsigned a = 0; a < cfg->n_axles; a++) {
            const ms_axle_cfg *ax = &cfg->axle[a];
            for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++)
                target[a][w] = (ax->steered && !ax->low_speed_only) ? s->angle_rad_[a][w] : 0;
        }
    }

    for (unsigned a = 0; a < MS_MAX_AXLES; a++) {
        for (unsigned w = 0; w < MS_WHEELS_PER_AXLE; w++) {
            if (a >= cfg->n_axles || !cfg->axle[a].steered) {
                s->angle_rad_[a][w] = 0;
                out->angle_rad[a][w] = 0;
                continue;
            }
            ms_q29_t mech = cfg->axle[a].wheel[w].mech_limit_rad;
            ms_q29_t t = target[a][w];
            if (t > mech) {
                t = mech;
                st |= MS_ST_SATURATED;
            } else if (t < -mech) {
                t = -mech;
                st |= MS_ST_SATURATED;
            }
            /* Both within +-pi/2: the difference fits easily. */
            ms_q29_t prev = s->angle_rad_[a][w];
            ms_q29_t dmax = s->slew_step_q29_[a][w];
            ms_q29_t d = t - prev;
            if (d > dmax) {
                d = dmax;
                st |= MS_ST_RATE_LIMITED;
            } else if (d < -dmax) {
                d = -dmax;
                st |= MS_ST_RATE_LIMITED;
            }
            s->angle_rad_[a][w] = prev + d;
            out->angle_rad[a][w] = prev + d;
        }
    }
    if (s->has_low_speed_axle_ && s->rear_authority_ < MS_Q29_ONE)
        st |= MS_ST_REAR_FADED;
    out->rear_authority = s->rear_authority_;
    out->status = st;
    return st;
}
