/* ms_yawref.c - the yaw-rate overshoot against the bicycle model's steady state, see ms_yawref.h. */
#include "ms_yawref.h"

#include <math.h>
#include <string.h>

#include "ms_bicycle.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int ms_yaw_overshoot_of(const ms_vehicle_params *vp, const ms_trace *tr, ms_yaw_overshoot *out)
{
    memset(out, 0, sizeof *out);
    if (!vp || !tr || tr->n == 0)
        return -1;
    ms_bicycle b;
    ms_vehicle_error err;
    const ms_vehicle_init_opts ic = { .dt_s = MS_R(0.005), .speed_mps = (ms_real)tr->buf[0].u_mps, .x_m = MS_R(0.0),
                                      .y_m = MS_R(0.0), .yaw_rad = MS_R(0.0) };
    if (ms_bicycle_init(&b, vp, &ic, &err) != MS_VEH_OK)
        return -1;
    unsigned used = 0;
    for (size_t i = 0; i < tr->n; i++) {
        const ms_sample *s = &tr->buf[i];
        ms_real steer[MS_MAX_WHEELS] = { 0 };
        for (unsigned w = 0; w < 2u * vp->n_axles; w++)
            steer[w] = (ms_real)s->steer_rad[w];
        ms_bicycle_steady ss;
        if (ms_bicycle_steady_state(&b, steer, (ms_real)s->u_mps, &ss) != MS_VEH_OK)
            continue;   /* below the model's speed range */
        used++;
        const double r = fabs(s->yaw_rate_radps) * 180.0 / M_PI, rs = fabs((double)ss.yaw_rate_radps) * 180.0 / M_PI;
        if (r > out->peak_dps) {
            out->peak_dps = r;
            out->peak_t_s = s->t_s;
        }
        if (rs > out->ref_peak_dps) {
            out->ref_peak_dps = rs;
            out->ref_peak_t_s = s->t_s;
        }
    }
    if (used == 0 || !(out->ref_peak_dps > 0.0))
        return -1;
    out->overshoot_pct = 100.0 * (out->peak_dps / out->ref_peak_dps - 1.0);
    return 0;
}
