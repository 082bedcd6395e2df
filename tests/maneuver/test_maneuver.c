/* test_maneuver.c - sim/ms_maneuver (the one maneuver loop) and sim/ms_fxbridge. */
#include <math.h>
#include <string.h>

#include "ms_fxbridge.h"
#include "ms_maneuver.h"
#include "ms_test.h"

typedef struct {
    unsigned calls, bad_times;
    uint32_t last_now;
    ms_q16_t first_speed, last_speed;
    int fail_at;                   /* provider call (1-based) that fails, 0 = never */
    uint32_t period_us;
    uint64_t next_us;
} prov;

static int provider(void *ctx, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out)
{
    prov *p = ctx;
    p->calls++;
    if (p->calls == 1)
        p->first_speed = in->speed_mps;
    p->last_speed = in->speed_mps;
    /* the engine calls at the first grid time at or after each period boundary */
    if (now_us < p->next_us || in->demand_time_us != now_us || in->speed_time_us != now_us || !in->speed_valid)
        p->bad_times++;
    while (p->next_us <= now_us)
        p->next_us += p->period_us;
    p->last_now = now_us;
    memset(out, 0, sizeof *out);
    out->angle_rad[0][0] = out->angle_rad[0][1] = in->demand;
    return p->fail_at && (int)p->calls == p->fail_at ? 7 : 0;
}

static void input(void *ctx, uint64_t t_us, ms_steer_input *in)
{
    (void)ctx;
    in->demand_kind = MS_DEMAND_ANGLE;
    in->demand = t_us < 500000u ? 0 : ms_q29_from_double(0.01);
    in->mapping = MS_MAP_LINEAR;
}

typedef struct {
    unsigned samples, commands, stop_after;
    uint64_t last_t_us;
    bool grid_ok;
    double last_steer;
} watch;

static bool on_sample(void *ctx, const ms_sample *s)
{
    watch *w = ctx;
    w->samples++;
    if (s->t_us != w->last_t_us + 3000u)
        w->grid_ok = false;
    w->last_t_us = s->t_us;
    w->last_steer = s->steer_rad[0];
    return w->stop_after && w->samples >= w->stop_after;
}

static void on_command(void *ctx, uint64_t t_us, const ms_steer_output *cmd)
{
    (void)t_us;
    (void)cmd;
    ((watch *)ctx)->commands++;
}

static ms_maneuver_result R;   /* large: not on the stack */

/* 3 ms steps, a 10 ms steering period (not a multiple): the provider runs at
 * the first step at or after each boundary (0, 12, 21, 30, 42, ... ms), the
 * wheel angles are held in between, every observer sees every step. */
static void test_grid_and_hold(void)
{
    const ms_maneuver_opts o = { MS_MODEL_BICYCLE, 5.0, 0.003, 1.2, 10000u };
    prov p = { .period_us = 10000u };
    watch a = { .grid_ok = true }, b = { .grid_ok = true };
    const ms_maneuver_demand d = { .input = input, .steer_pct = NULL, .ctx = NULL };
    const ms_maneuver_observer obs[2] = { { on_command, on_sample, &a }, { NULL, on_sample, &b } };
    MS_CHECK_EQ_INT(ms_maneuver_run(&ms_vehicle_ref8x8, &o, &d, provider, &p, obs, 2, &R), MS_MAN_DONE);
    MS_CHECK_EQ_INT(R.n_steps, 400);
    MS_CHECK_EQ_INT(R.steps, 400);
    MS_CHECK_EQ_INT(a.samples, 400);
    MS_CHECK_EQ_INT(b.samples, 400);
    MS_CHECK(a.grid_ok && b.grid_ok);
    MS_CHECK_EQ_INT(p.calls, 120);               /* one per 10 ms period of 1.2 s */
    MS_CHECK_EQ_INT(a.commands, p.calls);
    MS_CHECK_EQ_INT(p.bad_times, 0);
    MS_CHECK_EQ_INT(p.first_speed, ms_q16_from_double(5.0));   /* the target before the first step */
    MS_CHECK(fabs(a.last_steer - 0.01) < 1e-9);  /* the held command reached the model */
    MS_CHECK_EQ_INT(R.last.t_us, 1200000u);
}

/* An observer ends the run after a step; the others still see that step. */
static void test_stop_and_errors(void)
{
    const ms_maneuver_opts o = { MS_MODEL_BICYCLE, 5.0, 0.003, 1.2, 10000u };
    prov p = { .period_us = 10000u };
    watch a = { .grid_ok = true, .stop_after = 17 }, b = { .grid_ok = true };
    const ms_maneuver_demand d = { .input = input, .steer_pct = NULL, .ctx = NULL };
    const ms_maneuver_observer obs[2] = { { NULL, on_sample, &a }, { NULL, on_sample, &b } };
    MS_CHECK_EQ_INT(ms_maneuver_run(&ms_vehicle_ref8x8, &o, &d, provider, &p, obs, 2, &R), MS_MAN_STOPPED);
    MS_CHECK_EQ_INT(R.steps, 17);
    MS_CHECK_EQ_INT(b.samples, 17);
    /* the provider fails at its 5th call: the run ends before that step */
    prov q = { .period_us = 10000u, .fail_at = 5 };
    watch c = { .grid_ok = true };
    const ms_maneuver_observer one = { NULL, on_sample, &c };
    MS_CHECK_EQ_INT(ms_maneuver_run(&ms_vehicle_ref8x8, &o, &d, provider, &q, &one, 1, &R), MS_MAN_E_PROVIDER);
    MS_CHECK_EQ_INT(R.provider_rc, 7);
    MS_CHECK_EQ_INT(R.steps, 14);                /* calls at steps 0, 4, 7, 10, 14 */
    MS_CHECK_EQ_INT(c.samples, 14);
    /* a step that is not a whole number of microseconds is refused */
    ms_maneuver_opts bad = o;
    bad.dt_s = 0.0033333;
    MS_CHECK_EQ_INT(ms_maneuver_run(&ms_vehicle_ref8x8, &bad, &d, provider, &q, &one, 1, &R), MS_MAN_E_OPTS);
    MS_CHECK(strstr(R.field, "whole number of microseconds") != NULL);
    bad = o;
    bad.duration_s = 0.001;
    MS_CHECK_EQ_INT(ms_maneuver_run(&ms_vehicle_ref8x8, &bad, &d, provider, &q, &one, 1, &R), MS_MAN_E_OPTS);
    bad = o;
    bad.speed_mps = 1000.0;
    MS_CHECK_EQ_INT(ms_maneuver_run(&ms_vehicle_ref8x8, &bad, &d, provider, &q, &one, 1, &R), MS_MAN_E_MODEL);
}

/* The bridge rounds as the core does: to nearest, ties away from zero, saturating. */
static void test_bridge(void)
{
    const double lsb29 = ldexp(1.0, -29), lsb16 = ldexp(1.0, -16);
    MS_CHECK_EQ_INT(ms_q29_from_double(0.5 * lsb29), 1);
    MS_CHECK_EQ_INT(ms_q29_from_double(-0.5 * lsb29), -1);
    MS_CHECK_EQ_INT(ms_q29_from_double(2.5 * lsb29), 3);     /* not to even */
    MS_CHECK_EQ_INT(ms_q29_from_double(0.49 * lsb29), 0);
    MS_CHECK_EQ_INT(ms_q29_from_double(1.0), MS_Q29_ONE);
    MS_CHECK_EQ_INT(ms_q29_from_double(5.0), INT32_MAX);
    MS_CHECK_EQ_INT(ms_q29_from_double(-5.0), INT32_MIN);
    MS_CHECK_EQ_INT(ms_q29_from_double(NAN), 0);
    MS_CHECK_EQ_INT(ms_q16_from_double(-1.5 * lsb16), -2);
    MS_CHECK_EQ_INT(ms_q16_from_double(1e9), INT32_MAX);
    MS_CHECK(ms_q29_to_double(ms_q29_from_double(0.123456789)) - 0.123456789 <= lsb29 / 2);
    MS_CHECK_EQ_INT(ms_q16_to_double(MS_Q16_ONE * 3), 3);
}

int main(void)
{
    MS_RUN(test_grid_and_hold);
    MS_RUN(test_stop_and_errors);
    MS_RUN(test_bridge);
    return ms_test_finish();
}
