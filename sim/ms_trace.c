/* ms_trace.c - time-series recorder and CSV writer, see ms_trace.h. */
#include "ms_trace.h"

#include "ms_atomic_file.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

void ms_trace_init(ms_trace *tr, ms_trace_sample *buf, size_t capacity, double interval_s, uint8_t n_axles)
{
    tr->buf = buf;
    tr->capacity = buf ? capacity : 0;
    tr->interval_s = interval_s > 0.0 ? interval_s : 0.0;
    tr->n_axles = n_axles > MS_MAX_AXLES ? MS_MAX_AXLES : n_axles;
    ms_trace_reset(tr);
}

void ms_trace_reset(ms_trace *tr)
{
    tr->n = 0;
    tr->dropped = 0;
    tr->next_t_s = 0.0;
}

void ms_trace_record(ms_trace *tr, const ms_sample *s)
{
    /* half a microsecond of slack: sample times are sums of float steps */
    if (s->t_s + 5e-7 < tr->next_t_s)
        return;
    /* the next due time advances on the grid, so the interval does not drift */
    if (tr->interval_s > 0.0) {
        while (tr->next_t_s <= s->t_s + 5e-7)
            tr->next_t_s += tr->interval_s;
    }
    if (tr->n >= tr->capacity) {
        tr->dropped++;
        return;
    }
    tr->buf[tr->n++] = *s;
}

static bool trace_on_sample(void *ctx, const ms_sample *s)
{
    ms_trace_record(ctx, s);
    return false;
}

ms_maneuver_observer ms_trace_observer(ms_trace *tr)
{
    return (ms_maneuver_observer){ .on_command = NULL, .on_sample = tr ? trace_on_sample : NULL, .ctx = tr };
}

static const char *const wheel_name[MS_MAX_WHEELS] = {
    "L1", "R1", "L2", "R2", "L3", "R3", "L4", "R4", "L5", "R5", "L6", "R6"
};

int ms_trace_write_csv(const ms_trace *tr, const char *path, char *err, size_t errlen)
{
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) != 0) {
        snprintf(err, errlen, "%s: cannot create: %s", path, ms_atomic_strerror(errno));
        return -1;
    }
    FILE *f = af.f;
    const unsigned nw = 2u * tr->n_axles;
    fprintf(f, "t_s,x_m,y_m,yaw_deg,fl_x_m,fl_y_m,fr_x_m,fr_y_m,rl_x_m,rl_y_m,rr_x_m,rr_y_m,"
               "curb_l_x_m,curb_l_y_m,curb_r_x_m,curb_r_y_m,speed_mps,yaw_rate_dps,roll_deg,"
               "lat_acc_cog_g,lat_acc_body_g,throttle,brake,steer_pct");
    for (unsigned i = 0; i < nw; i++)
        fprintf(f, ",steer_%s_deg", wheel_name[i]);
    for (unsigned i = 0; i < nw; i++)
        fprintf(f, ",slip_%s_deg", wheel_name[i]);
    for (unsigned i = 0; i < nw; i++)
        fprintf(f, ",fy_%s_n", wheel_name[i]);
    for (unsigned i = 0; i < nw; i++)
        fprintf(f, ",fz_%s_n", wheel_name[i]);
    fprintf(f, ",lifted_mask\n");
    const double r2d = 57.29577951308232, g = 9.80665;
    for (size_t k = 0; k < tr->n; k++) {
        const ms_trace_sample *s = &tr->buf[k];
        fprintf(f, "%.4f,%.6f,%.6f,%.5f", s->t_s, s->x_m, s->y_m, s->yaw_rad * r2d);
        for (unsigned c = 0; c < 4; c++)
            fprintf(f, ",%.6f,%.6f", s->corner_x_m[c], s->corner_y_m[c]);
        for (unsigned c = 0; c < 2; c++)
            fprintf(f, ",%.6f,%.6f", s->curb_x_m[c], s->curb_y_m[c]);
        fprintf(f, ",%.6f,%.5f,%.5f,%.6f,%.6f,%.5f,%.5f,%.4f", s->speed_mps, s->yaw_rate_radps * r2d,
                s->roll_rad * r2d, s->lat_acc_cog_mps2 / g, s->lat_acc_body_mps2 / g, s->throttle,
                s->brake, s->steer_pct);
        for (unsigned i = 0; i < nw; i++)
            fprintf(f, ",%.5f", s->steer_rad[i] * r2d);
        for (unsigned i = 0; i < nw; i++)
            fprintf(f, ",%.5f", s->slip_rad[i] * r2d);
        for (unsigned i = 0; i < nw; i++)
            fprintf(f, ",%.2f", s->fy_n[i]);
        for (unsigned i = 0; i < nw; i++)
            fprintf(f, ",%.2f", s->fz_n[i]);
        fprintf(f, ",%u\n", (unsigned)s->lifted);
    }
    if (ms_atomic_commit(&af) != 0) {
        snprintf(err, errlen, "%s: write failed: %s", path, ms_atomic_strerror(errno));
        return -1;
    }
    return 0;
}
