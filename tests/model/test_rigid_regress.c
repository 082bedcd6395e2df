/* test_rigid_regress.c - the nonlinear model with rigid, vertical-kingpin
 * wheels and a tire without aligning moment is today's model, bit for bit.
 *
 * tests/model/rigid_model_ref.txt was written by the model as it was before
 * kingpin geometry, compliance steer and the PAC2002 aligning moment were
 * added (issue 12): three maneuvers (the original configuration's 10 km/h
 * turn, an 80 km/h double steer pulse, a 40 km/h braking turn), every state
 * and per-wheel output at sampled times, as hex floats.  With every new
 * parameter at zero the model must reproduce that file exactly.
 *
 *   build/tests/test_rigid_regress                 compare (run from the repository root)
 *   build/tests/test_rigid_regress --write [--file PATH]   regenerate on purpose
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_test.h"
#include "ms_test_files.h"
#include "ms_test_ref.h"
#include "ms_test_rigid.h"
#include "ms_turn.h"
#include "ms_vehicle.h"

#define DEFAULT_FILE "tests/model/rigid_model_ref.txt"
#define D2R (3.14159265358979323846 / 180.0)

static const char *g_file = DEFAULT_FILE;

typedef struct {
    char *buf;
    size_t len, cap;
    int oom;
} text_t;

static void emit(text_t *t, const char *fmt, ...)
{
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof line) {
        t->oom = 1;
        return;
    }
    if (t->len + (size_t)n + 1 > t->cap) {
        size_t nc = t->cap ? 2 * t->cap : 65536;
        while (nc < t->len + (size_t)n + 1)
            nc *= 2;
        char *nb = realloc(t->buf, nc);
        if (!nb) {
            t->oom = 1;
            return;
        }
        t->buf = nb;
        t->cap = nc;
    }
    memcpy(t->buf + t->len, line, (size_t)n + 1);
    t->len += (size_t)n;
}

/* The model as it was: the reference 8x8 made rigid (ms_test_rigid.h), with the
 * three parameters the recalibration on METHOD.md 1.1 + 1.2 changed set back to
 * the values the reference was written with. */
static ms_vehicle_params rigid_vehicle(void)
{
    ms_vehicle_params p = ms_test_rigid(ms_vehicle_ref8x8);
    p.tire.lky = (ms_real)0.9203;
    p.cog_height_m = (ms_real)1.1751;
    p.roll_stiffness_nm_per_rad = (ms_real)608400.0;
    return p;
}

static void emit_out(text_t *t, char tag, const ms_vehicle_out *o, unsigned nw)
{
    emit(t, "%c t=%a x=%a y=%a psi=%a u=%a v=%a r=%a phi=%a phid=%a ay=%a ayb=%a ax=%a thr=%a brk=%a\n", tag,
         (double)o->t_s, (double)o->x_m, (double)o->y_m, (double)o->yaw_rad, (double)o->u_mps, (double)o->v_mps,
         (double)o->yaw_rate_radps, (double)o->roll_rad, (double)o->roll_rate_radps, (double)o->lat_acc_cog_mps2,
         (double)o->lat_acc_body_mps2, (double)o->lon_acc_mps2, (double)o->throttle, (double)o->brake);
    emit(t, "%c  corners %a %a %a %a %a %a %a %a curb %a %a %a %a lifted %u\n", tag, (double)o->corner_x_m[0],
         (double)o->corner_y_m[0], (double)o->corner_x_m[1], (double)o->corner_y_m[1], (double)o->corner_x_m[2],
         (double)o->corner_y_m[2], (double)o->corner_x_m[3], (double)o->corner_y_m[3], (double)o->curb_x_m[0],
         (double)o->curb_y_m[0], (double)o->curb_x_m[1], (double)o->curb_y_m[1], (unsigned)o->lifted);
    for (unsigned i = 0; i < nw; i++)
        emit(t, "%c  w%u steer=%a slip=%a kappa=%a fx=%a fy=%a fz=%a\n", tag, i, (double)o->steer_rad[i],
             (double)o->slip_rad[i], (double)o->kappa[i], (double)o->fx_n[i], (double)o->fy_n[i],
             (double)o->fz_n[i]);
}

/* One maneuver: steer(t) per wheel from fn, target speed from spd; sampled every `every` steps. */
typedef void (*steer_fn)(double t, ms_real *steer, double *target);

static void run(text_t *t, char tag, const ms_vehicle_params *p, double dt, double v0, double dur, long every,
                steer_fn fn)
{
    ms_vehicle v;
    ms_vehicle_error e;
    ms_vehicle_init_opts ic = { (ms_real)dt, (ms_real)v0, 0, 0, 0 };
    if (ms_vehicle_init(&v, p, &ic, &e) != MS_VEH_OK) {
        emit(t, "%c init failed: %s\n", tag, e.field ? e.field : "?");
        return;
    }
    ms_real steer[MS_MAX_WHEELS] = { 0 };
    ms_vehicle_out o;
    memset(&o, 0, sizeof o);
    long n = lround(dur / dt);
    for (long k = 0; k < n; k++) {
        double target = v0;
        fn((double)k * dt, steer, &target);
        if (ms_vehicle_step(&v, steer, (ms_real)target, &o, &e) != MS_VEH_OK) {
            emit(t, "%c step %ld failed: %s\n", tag, k, e.field ? e.field : "?");
            return;
        }
        if ((k + 1) % every == 0)
            emit_out(t, tag, &o, 2u * p->n_axles);
    }
}

static const double original_iso_deg[8] = { 27.0, 23.0, 13.7, 8.39, -13.7, -8.39, -27.0, -23.0 };

static void steer_turn(double t, ms_real *steer, double *target)
{
    (void)target;
    double s = ms_step_cubic(t, 0, 0, 10, 1);
    for (unsigned i = 0; i < 8; i++)
        steer[i] = (ms_real)(original_iso_deg[i] * D2R * s);
}

/* 80 km/h: axles 1-2 steered 3/2 deg left and back, then right, rear axles 0. */
static void steer_pulse(double t, ms_real *steer, double *target)
{
    (void)target;
    double s = ms_step_cubic(t, 0.5, 0, 1.6, 1) - ms_step_cubic(t, 1.6, 0, 2.7, 2) + ms_step_cubic(t, 2.7, 0, 3.8, 1);
    const double d[8] = { 3.0, 2.8, 2.0, 1.9, 0, 0, 0, 0 };
    for (unsigned i = 0; i < 8; i++)
        steer[i] = (ms_real)(d[i] * D2R * s);
}

/* 40 km/h, speed target dropped to 30 km/h at 2 s (brakes), all axles steered. */
static void steer_brake(double t, ms_real *steer, double *target)
{
    double s = ms_step_cubic(t, 0, 0, 3, 1);
    for (unsigned i = 0; i < 8; i++)
        steer[i] = (ms_real)(original_iso_deg[i] * 0.15 * D2R * s);
    if (t >= 2.0)
        *target = 30.0 / 3.6;
}

static text_t generate(void)
{
    text_t t = { 0 };
    ms_vehicle_params p = rigid_vehicle();
    emit(&t, "# multisteer: the rigid nonlinear model's outputs (tests/model/test_rigid_regress.c)\n");
    run(&t, 'A', &p, 0.005, 10.0 / 3.6, 30.0, 400, steer_turn);
    run(&t, 'B', &p, 0.001, 80.0 / 3.6, 6.0, 250, steer_pulse);
    run(&t, 'C', &p, 0.002, 40.0 / 3.6, 8.0, 250, steer_brake);
    /* the steady turn's figures through sim/ms_turn.c */
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    const int32_t mdeg[8] = { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };
    ms_turn_result r;
    if (ms_turn_run_local(&p, &o, mdeg, NULL, &r) == MS_TURN_OK)
        emit(&t, "T radius=%a lsq=%a cog=%a slip=%a wheel=%d ay=%a ayb=%a roll=%a yaw=%a minfz=%a steady=%d\n",
             r.radius_mm, r.radius_lsq_mm, r.radius_cog_mm, r.max_slip_deg, r.max_slip_wheel, r.lat_acc_cog_g,
             r.lat_acc_body_g, r.roll_deg, r.yaw_rate_dps, r.min_fz_n, r.steady ? 1 : 0);
    else
        emit(&t, "T failed\n");
    return t;
}

static void test_rigid_model_unchanged(void)
{
    char *f = ms_test_slurp(g_file);
    if (!f) {
        ms_test_failf(__FILE__, __LINE__, "cannot read %s (run from the repository root)", g_file);
        return;
    }
    text_t t = generate();
    size_t flen = strlen(f);
    if (t.oom || t.len != flen || memcmp(t.buf, f, flen) != 0) {
        ms_test_failf(__FILE__, __LINE__, "%s differs from the model at line %zu (sizes %zu vs %zu)", g_file,
                      ms_test_ref_diff_line(f, flen, t.buf, t.len), flen, t.len);
    }
    free(t.buf);
    free(f);
}

static int write_ref(void)
{
    text_t t = generate();
    if (t.oom) {
        fprintf(stderr, "test_rigid_regress: out of memory\n");
        return 1;
    }
    if (ms_test_ref_write("test_rigid_regress", g_file, t.buf, t.len) != 0)
        return 1;
    printf("ref_file=%s\nref_bytes=%zu\n", g_file, t.len);
    free(t.buf);
    return 0;
}

int main(int argc, char **argv)
{
    int write = 0;
    const int rc = ms_test_ref_args(argc, argv, "the rigid nonlinear model", DEFAULT_FILE, &write, &g_file);
    if (rc >= 0)
        return rc;
    if (write)
        return write_ref();
    MS_RUN(test_rigid_model_unchanged);
    return ms_test_finish();
}
