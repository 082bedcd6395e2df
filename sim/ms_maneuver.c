/* ms_maneuver.c - the maneuver loop, see ms_maneuver.h. */
#include "ms_maneuver.h"

#include <math.h>
#include <string.h>

#include "ms_fxbridge.h"

void ms_sample_from_out(const ms_vehicle_out *o, uint64_t t_us, ms_sample *s)
{
    s->t_us = t_us;
    s->t_s = (double)o->t_s;
    s->x_m = (double)o->x_m;
    s->y_m = (double)o->y_m;
    s->yaw_rad = (double)o->yaw_rad;
    for (unsigned c = 0; c < 4; c++) {
        s->corner_x_m[c] = (double)o->corner_x_m[c];
        s->corner_y_m[c] = (double)o->corner_y_m[c];
    }
    for (unsigned c = 0; c < 2; c++) {
        s->curb_x_m[c] = (double)o->curb_x_m[c];
        s->curb_y_m[c] = (double)o->curb_y_m[c];
    }
    s->u_mps = (double)o->u_mps;
    s->v_mps = (double)o->v_mps;
    s->speed_mps = (double)o->speed_mps;
    s->yaw_rate_radps = (double)o->yaw_rate_radps;
    s->roll_rad = (double)o->roll_rad;
    s->roll_rate_radps = (double)o->roll_rate_radps;
    s->lat_acc_cog_mps2 = (double)o->lat_acc_cog_mps2;
    s->lat_acc_body_mps2 = (double)o->lat_acc_body_mps2;
    s->lon_acc_mps2 = (double)o->lon_acc_mps2;
    s->throttle = (double)o->throttle;
    s->brake = (double)o->brake;
    s->steer_pct = 0.0;
    const unsigned nw = o->n_axles <= MS_MAX_AXLES ? 2u * o->n_axles : MS_MAX_WHEELS;
    for (unsigned i = 0; i < nw; i++) {
        s->steer_rad[i] = (double)o->steer_rad[i];
        s->slip_rad[i] = (double)o->slip_rad[i];
        s->kappa[i] = (double)o->kappa[i];
        s->fx_n[i] = (double)o->fx_n[i];
        s->fy_n[i] = (double)o->fy_n[i];
        s->fz_n[i] = (double)o->fz_n[i];
    }
    s->lifted = o->lifted;
    s->on_stop = o->on_stop;
    s->n_axles = o->n_axles;
}

ms_maneuver_end ms_maneuver_grid(const ms_maneuver_opts *o, uint64_t *dt_us, uint64_t *n_steps,
                                 const char **field)
{
    if (!isfinite(o->dt_s) || o->dt_s < 1e-5 || o->dt_s > 0.02) {
        *field = "dt_s (allowed 1e-5..0.02 s)";
        return MS_MAN_E_OPTS;
    }
    const double us = o->dt_s * 1e6;
    if (fabs(us - floor(us + 0.5)) > 1e-6) {
        *field = "dt_s (allowed: a whole number of microseconds)";
        return MS_MAN_E_OPTS;
    }
    if (!isfinite(o->duration_s) || o->duration_s <= 0.0 || o->duration_s > 3600.0) {
        *field = "duration_s (allowed (0, 3600] s)";
        return MS_MAN_E_OPTS;
    }
    *dt_us = (uint64_t)llround(us);
    *n_steps = (uint64_t)llround(o->duration_s * 1e6) / *dt_us;
    if (*n_steps == 0) {
        *field = "duration_s (allowed: at least one step of dt_s)";
        return MS_MAN_E_OPTS;
    }
    return MS_MAN_DONE;
}

static ms_maneuver_end end_with(ms_maneuver_result *r, ms_maneuver_end e, const char *field)
{
    r->end = e;
    r->field = field;
    return e;
}

ms_maneuver_end ms_maneuver_run(const ms_vehicle_params *vp, const ms_maneuver_opts *o,
                                const ms_maneuver_demand *demand, ms_steer_provider provider, void *provider_ctx,
                                const ms_maneuver_observer *obs, size_t n_obs, ms_maneuver_result *r)
{
    memset(r, 0, sizeof *r);
    r->field = "";
    if (!vp || !o || !demand || !demand->input || !provider || (n_obs && !obs))
        return end_with(r, MS_MAN_E_OPTS, "vehicle / opts / demand / provider / observers");
    if (o->model != MS_MODEL_NONLINEAR && o->model != MS_MODEL_BICYCLE)
        return end_with(r, MS_MAN_E_OPTS, "model");
    const char *field = "";
    if (ms_maneuver_grid(o, &r->dt_us, &r->n_steps, &field) != MS_MAN_DONE)
        return end_with(r, MS_MAN_E_OPTS, field);
    if (o->steer_period_us == 0 || o->steer_period_us > 1000000u)
        return end_with(r, MS_MAN_E_OPTS, "steer_period_us (allowed 1..1000000)");

    /* The model state is large (two models in a union): a local is fine on a
     * thread's stack and keeps the run reentrant. */
    ms_model m;
    const ms_vehicle_init_opts ic = { .dt_s = (ms_real)o->dt_s, .speed_mps = (ms_real)o->speed_mps,
                                      .x_m = MS_R(0.0), .y_m = MS_R(0.0), .yaw_rad = MS_R(0.0) };
    if (ms_model_init(&m, o->model, vp, &ic, &r->model_err) != MS_VEH_OK)
        return end_with(r, MS_MAN_E_MODEL, r->model_err.field);

    ms_real steer[MS_MAX_WHEELS] = { 0 };
    ms_vehicle_out out;
    memset(&out, 0, sizeof out);
    double speed_meas = o->speed_mps;   /* speed signal to the steering: the last model output */
    uint64_t next_steer_us = 0;
    ms_sample *s = &r->last;
    for (uint64_t k = 0; k < r->n_steps; k++) {
        const uint64_t t_us = k * r->dt_us;
        if (t_us >= next_steer_us) {
            ms_steer_input in;
            memset(&in, 0, sizeof in);
            demand->input(demand->ctx, t_us, &in);
            in.demand_time_us = (uint32_t)t_us;
            in.speed_valid = true;
            in.speed_mps = ms_q16_from_double(speed_meas);
            in.speed_time_us = (uint32_t)t_us;
            ms_steer_output cmd;
            const int rc = provider(provider_ctx, &in, (uint32_t)t_us, &cmd);
            if (rc != 0) {
                r->provider_rc = rc;
                return end_with(r, MS_MAN_E_PROVIDER, "provider");
            }
            for (unsigned a = 0; a < vp->n_axles; a++)
                for (unsigned side = 0; side < MS_WHEELS_PER_AXLE; side++)
                    steer[ms_wheel_index(a, side)] = ms_q29_to_real(cmd.angle_rad[a][side]);
            for (size_t i = 0; i < n_obs; i++)
                if (obs[i].on_command)
                    obs[i].on_command(obs[i].ctx, t_us, &cmd);
            next_steer_us += o->steer_period_us;
        }
        if (ms_model_step(&m, steer, (ms_real)o->speed_mps, &out, &r->model_err) != MS_VEH_OK)
            return end_with(r, MS_MAN_E_MODEL, r->model_err.field);
        speed_meas = (double)out.speed_mps;
        ms_sample_from_out(&out, t_us + r->dt_us, s);
        if (demand->steer_pct)
            s->steer_pct = demand->steer_pct(demand->ctx, s);
        r->steps = k + 1u;
        bool stop = false;
        for (size_t i = 0; i < n_obs; i++)
            if (obs[i].on_sample && obs[i].on_sample(obs[i].ctx, s))
                stop = true;
        if (stop)
            return end_with(r, MS_MAN_STOPPED, "");
    }
    return end_with(r, MS_MAN_DONE, "");
}
