/* test_yawref.c - the yaw-rate overshoot (sim/ms_yawref.h): the formula on
 * samples built from the bicycle model's own steady state (0 % when the yaw
 * rate is that steady state, +10 % / -20 % when it is scaled), the rear axles'
 * angles counted, samples below the model's speed skipped, the refusals; and
 * a real run: the bicycle model's own steady turn (its yaw rate converges to
 * the reference it is measured against) has no overshoot beyond its settling. */
#include <math.h>
#include <string.h>

#include "ms_bicycle.h"
#include "ms_test.h"
#include "ms_turn.h"
#include "ms_cfgfile.h"
#include "ms_yawref.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static ms_trace_sample buf[64];

static double ss_yaw_dps(const double *steer, double u)
{
    ms_bicycle b;
    ms_vehicle_error e;
    const ms_vehicle_init_opts ic = { .dt_s = 0.005, .speed_mps = u, .x_m = 0, .y_m = 0, .yaw_rad = 0 };
    MS_CHECK_EQ_INT(ms_bicycle_init(&b, &ms_vehicle_ref8x8, &ic, &e), MS_VEH_OK);
    ms_real s[MS_MAX_WHEELS] = { 0 };
    for (int w = 0; w < 8; w++)
        s[w] = steer[w];
    ms_bicycle_steady ss;
    MS_CHECK_EQ_INT(ms_bicycle_steady_state(&b, s, u, &ss), MS_VEH_OK);
    return ss.yaw_rate_radps * 180.0 / M_PI;
}

/* n samples at u with front angles rising to peak_rad (rear at rear_ratio of the front)
 * and yaw rates scale times their steady state. */
static void fill(ms_trace *tr, unsigned n, double u, double peak_rad, double rear_ratio, double scale)
{
    memset(buf, 0, sizeof buf);
    ms_trace_init(tr, buf, 64, 0.0, 4);
    for (unsigned i = 0; i < n; i++) {
        ms_sample s;
        memset(&s, 0, sizeof s);
        s.t_s = 0.1 * i;
        s.u_mps = u;
        s.n_axles = 4;
        const double d = peak_rad * (double)(i + 1) / n;
        s.steer_rad[0] = s.steer_rad[1] = d;
        s.steer_rad[2] = s.steer_rad[3] = 0.5 * d;
        s.steer_rad[6] = s.steer_rad[7] = rear_ratio * d;
        s.yaw_rate_radps = u < 1.0 ? 0.1 : scale * ss_yaw_dps(s.steer_rad, u) * M_PI / 180.0;
        ms_trace_record(tr, &s);
    }
}

static void test_formula(void)
{
    ms_trace tr;
    ms_yaw_overshoot y;
    fill(&tr, 10, 20.0, 0.02, 0.0, 1.0);
    MS_CHECK_EQ_INT(ms_yaw_overshoot_of(&ms_vehicle_ref8x8, &tr, &y), 0);
    MS_CHECK_NEAR(y.overshoot_pct, 0.0, 1e-9);
    MS_CHECK_NEAR(y.peak_t_s, 0.9, 1e-12);
    fill(&tr, 10, 20.0, 0.02, 0.0, 1.1);
    MS_CHECK_EQ_INT(ms_yaw_overshoot_of(&ms_vehicle_ref8x8, &tr, &y), 0);
    MS_CHECK_NEAR(y.overshoot_pct, 10.0, 1e-9);
    fill(&tr, 10, 20.0, 0.02, 0.0, 0.8);
    MS_CHECK_EQ_INT(ms_yaw_overshoot_of(&ms_vehicle_ref8x8, &tr, &y), 0);
    MS_CHECK_NEAR(y.overshoot_pct, -20.0, 1e-9);
    /* the rear axles' angles are part of the reference: in phase they lower it */
    const double front_only = y.ref_peak_dps;
    fill(&tr, 10, 20.0, 0.02, 0.25, 0.8);
    MS_CHECK_EQ_INT(ms_yaw_overshoot_of(&ms_vehicle_ref8x8, &tr, &y), 0);
    MS_CHECK(y.ref_peak_dps < 0.9 * front_only);
    MS_CHECK_NEAR(y.overshoot_pct, -20.0, 1e-9);
    /* below the model's speed range: no sample counts */
    fill(&tr, 10, 0.01, 0.02, 0.0, 1.0);
    MS_CHECK_EQ_INT(ms_yaw_overshoot_of(&ms_vehicle_ref8x8, &tr, &y), -1);
    /* no steering: no reference */
    fill(&tr, 10, 20.0, 0.0, 0.0, 1.0);
    MS_CHECK_EQ_INT(ms_yaw_overshoot_of(&ms_vehicle_ref8x8, &tr, &y), -1);
    ms_trace_init(&tr, buf, 64, 0.0, 4);
    MS_CHECK_EQ_INT(ms_yaw_overshoot_of(&ms_vehicle_ref8x8, &tr, &y), -1);
}

static ms_trace_sample turn_buf[6000];

static void test_bicycle_turn_converges_to_its_reference(void)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    o.model = MS_MODEL_BICYCLE;
    o.speed_mps = 40.0 / 3.6;
    ms_trace tr;
    ms_trace_init(&tr, turn_buf, 6000, 0.01, 4);
    ms_turn_result r;
    MS_CHECK_EQ_INT(ms_turn_run_local(&ms_vehicle_ref8x8, &o, ms_maxangles_original.thesis_mdeg, &tr, &r),
                    MS_TURN_OK);
    ms_yaw_overshoot y;
    MS_CHECK_EQ_INT(ms_yaw_overshoot_of(&ms_vehicle_ref8x8, &tr, &y), 0);
    MS_CHECK_MSG(fabs(y.overshoot_pct) < 0.5, "overshoot %.3f %% (peak %.3f, ref %.3f deg/s)", y.overshoot_pct,
                 y.peak_dps, y.ref_peak_dps);
}

int main(void)
{
    MS_RUN(test_formula);
    MS_RUN(test_bicycle_turn_converges_to_its_reference);
    return ms_test_finish();
}
