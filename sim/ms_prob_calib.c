/* ms_prob_calib.c - calibration problem (see ms_prob_calib.h). */
#include "ms_prob_calib.h"

#include <math.h>
#include <string.h>


const int32_t ms_calib_config_mdeg[MS_CALIB_CONFIGS][8] = {
    { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 },   /* METHOD.md 1.1 */
    { -27600, -9400, 11900, 28800, -20900, -7000, 7900, 22200 },    /* METHOD.md 1.2: run 1 */
};
const double ms_calib_target[MS_CALIB_FIGURES] = { 7432.84, 4.6, 0.202, 3.658, 7621.46, 1.38, 0.194, 3.491 };
const double ms_calib_scale[MS_CALIB_FIGURES] = { 1.0, 0.01, 0.001, 0.01, 1.0, 0.01, 0.001, 0.01 };

static const char *const gene_names[MS_CALIB_GENES] = {
    "tire.lky", "cog_height_m", "roll_stiffness_nm_per_rad", "kingpin_inclination_deg", "caster_deg",
    "scrub_radius_m", "caster_trail_m", "front.compliance_steer_deg_per_knm", "rear.compliance_steer_deg_per_knm",
    "front.compliance_steer_deg_per_kn", "rear.compliance_steer_deg_per_kn"
};
static const char *const fig_names[MS_CALIB_FIGURES] = {
    "original_radius_mm", "original_max_slip_deg", "original_lat_acc_body_g", "original_roll_deg",
    "run1_radius_mm", "run1_max_slip_deg", "run1_lat_acc_body_g", "run1_roll_deg"
};
static const char *const config_names[MS_CALIB_CONFIGS] = { "original", "run1" };
/* Bounds: docs/model.md's plausible ranges (heavy-truck kingpin geometry and compliance, sourced
 * there) and the reference vehicle's class for the rest. */
static const double glo[MS_CALIB_GENES] = { 0.70, 1.10, 4.0e5, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 };
static const double ghi[MS_CALIB_GENES] = { 1.30, 1.60, 1.2e6, 10.0, 6.0, 0.10, 0.065, 1.5, 1.5, 0.15, 0.15 };

const char *ms_calib_gene_name(unsigned k) { return k < MS_CALIB_GENES ? gene_names[k] : "?"; }
const char *ms_calib_figure_name(unsigned i) { return i < MS_CALIB_FIGURES ? fig_names[i] : "?"; }
const char *ms_calib_config_name(unsigned c) { return c < MS_CALIB_CONFIGS ? config_names[c] : "?"; }

bool ms_prob_calib_init(ms_prob_calib *c, const ms_vehicle_params *base, const ms_turn_opts *o)
{
    memset(c, 0, sizeof *c);
    if (!base || base->n_axles != 4)
        return false;
    c->base = *base;
    c->opts = *o;
    memcpy(c->lo, glo, sizeof glo);
    memcpy(c->hi, ghi, sizeof ghi);
    return true;
}

void ms_prob_calib_apply(const ms_prob_calib *c, const double *g, ms_vehicle_params *out)
{
    *out = c->base;
    out->tire.lky = (ms_real)g[0];
    out->cog_height_m = (ms_real)g[1];
    out->roll_stiffness_nm_per_rad = (ms_real)g[2];
    for (unsigned a = 0; a < out->n_axles; a++) {
        ms_axle_params *ax = &out->axle[a];
        const unsigned rear = 2u * a >= out->n_axles;
        ax->kingpin_inclination_deg = (ms_real)g[3];
        ax->caster_deg = (ms_real)g[4];
        ax->scrub_radius_m = (ms_real)g[5];
        ax->caster_trail_m = (ms_real)g[6];
        ax->compliance_steer_deg_per_knm = (ms_real)g[7 + rear];
        ax->compliance_steer_deg_per_kn = (ms_real)g[9 + rear];
    }
}

void ms_prob_calib_current(const ms_prob_calib *c, double *g)
{
    const ms_vehicle_params *b = &c->base;
    g[0] = (double)b->tire.lky;
    g[1] = (double)b->cog_height_m;
    g[2] = (double)b->roll_stiffness_nm_per_rad;
    g[3] = (double)b->axle[0].kingpin_inclination_deg;
    g[4] = (double)b->axle[0].caster_deg;
    g[5] = (double)b->axle[0].scrub_radius_m;
    g[6] = (double)b->axle[0].caster_trail_m;
    g[7] = (double)b->axle[0].compliance_steer_deg_per_knm;
    g[8] = (double)b->axle[2].compliance_steer_deg_per_knm;
    g[9] = (double)b->axle[0].compliance_steer_deg_per_kn;
    g[10] = (double)b->axle[2].compliance_steer_deg_per_kn;
}

ms_turn_status ms_prob_calib_eval(const ms_prob_calib *c, const double *g, const ms_turn_opts *o, ms_calib_eval *ev)
{
    ms_vehicle_params vp;
    ms_prob_calib_apply(c, g, &vp);
    memset(ev, 0, sizeof *ev);
    ev->fitness = -1e12;
    for (unsigned k = 0; k < MS_CALIB_CONFIGS; k++) {
        ms_turn_result res;
        const ms_turn_status st = ms_turn_run_local(&vp, o, ms_calib_config_mdeg[k], NULL, &res);
        if (st != MS_TURN_OK)
            return st;
        if (res.lost)   /* spun out or left the model's range: no figures */
            return MS_TURN_E_MODEL;
        double *f = &ev->figures[4 * k];
        f[0] = res.radius_mm;
        f[1] = res.max_slip_deg;
        f[2] = fabs(res.lat_acc_body_g);
        f[3] = fabs(res.roll_deg);
        ev->max_slip_wheel[k] = res.max_slip_wheel;
        ev->max_compliance_steer_deg[k] = res.max_compliance_steer_deg;
    }
    double s = 0.0;
    for (int i = 0; i < MS_CALIB_FIGURES; i++) {
        const double r = (ev->figures[i] - ms_calib_target[i]) / ms_calib_scale[i];
        s += r * r;
    }
    ev->fitness = -s;
    return MS_TURN_OK;
}

ms_turn_status ms_prob_calib_figures(const ms_prob_calib *c, const double *g, double *fig, double *fitness)
{
    ms_calib_eval ev;
    const ms_turn_status st = ms_prob_calib_eval(c, g, &c->opts, &ev);
    memcpy(fig, ev.figures, sizeof ev.figures);
    *fitness = ev.fitness;
    return st;
}

double ms_prob_calib_radius_sensitivity(const ms_prob_calib *c, const double *g, const ms_turn_opts *o,
                                        unsigned wheel, ms_turn_status *st)
{
    ms_vehicle_params vp;
    ms_prob_calib_apply(c, g, &vp);
    /* thesis order L1..L4 R1..R4; more lock = larger magnitude */
    const unsigned k = (wheel % 2u) * 4u + wheel / 2u;
    int32_t more[8];
    memcpy(more, ms_calib_config_mdeg[0], sizeof more);
    if (wheel >= 8u) {
        *st = MS_TURN_E_OPTS;
        return 0.0;
    }
    more[k] += more[k] < 0 ? -100 : 100;
    ms_turn_result r0, r1;
    *st = ms_turn_run_local(&vp, o, ms_calib_config_mdeg[0], NULL, &r0);
    if (*st == MS_TURN_OK)
        *st = ms_turn_run_local(&vp, o, more, NULL, &r1);
    return *st == MS_TURN_OK ? r1.radius_mm - r0.radius_mm : 0.0;
}

double ms_prob_calib_slip_bound(const ms_prob_calib *c, const double *g, const ms_turn_opts *o, unsigned config,
                                ms_turn_status *st)
{
    if (config >= MS_CALIB_CONFIGS) {
        *st = MS_TURN_E_OPTS;
        return 0.0;
    }
    ms_vehicle_params vp;
    ms_prob_calib_apply(c, g, &vp);
    ms_trace_sample buf[2];
    ms_trace tr;
    ms_trace_init(&tr, buf, 2, 0.0, vp.n_axles);
    ms_turn_result res;
    ms_turn_opts oo = *o;
    oo.early_stop = true;   /* the settled state: its last step is the one recorded below */
    *st = ms_turn_run_local(&vp, &oo, ms_calib_config_mdeg[config], NULL, &res);
    if (*st != MS_TURN_OK)
        return 0.0;
    /* the settled turn's last state: run it again recording only that step */
    oo.duration_s = res.simulated_s;
    oo.window_start_s = res.simulated_s - 1.0;
    oo.early_stop = false;
    tr.interval_s = res.simulated_s - 0.5 * oo.dt_s;
    *st = ms_turn_run_local(&vp, &oo, ms_calib_config_mdeg[config], &tr, &res);
    if (*st != MS_TURN_OK || tr.n == 0) {
        *st = *st == MS_TURN_OK ? MS_TURN_E_OPTS : *st;
        return 0.0;
    }
    const ms_trace_sample *s = &tr.buf[tr.n - 1];
    const double need = (double)vp.mass_kg * fabs(res.lat_acc_cog_g) * 9.80665;
    double fx = 0.0;
    for (unsigned i = 0; i < 2u * vp.n_axles; i++)
        fx += fabs(s->fx_n[i]);
    /* the force all eight tires give at one slip, pure side slip (the most a tire gives) */
    double lo = 0.0, hi = 0.25;
    for (int it = 0; it < 60; it++) {
        const double a = 0.5 * (lo + hi);
        double sum = fx;
        for (unsigned i = 0; i < 2u * vp.n_axles; i++) {
            ms_tire_load ld;
            /* the tire's inclination is -camber on both sides (the right one is mirrored) */
            ms_tire_set_load(&vp.tire, (ms_real)s->fz_n[i], -(ms_real)s->camber_rad[i], &ld);
            ms_tire_force fp, fm;
            ms_tire_force_eval(&vp.tire, &ld, 0, (ms_real)a, &fp);
            ms_tire_force_eval(&vp.tire, &ld, 0, (ms_real)-a, &fm);
            sum += fmax(fabs((double)fp.fy_n), fabs((double)fm.fy_n));
        }
        if (sum >= need)
            hi = a;
        else
            lo = a;
    }
    return hi * 57.29577951308232;
}

static int calib_eval(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)seed;
    double fig[MS_CALIB_FIGURES];
    const ms_turn_status st = ms_prob_calib_figures(ctx, g, fig, &out->fitness);
    out->violation = st == MS_TURN_OK ? 0.0 : 1.0;
    return 0;
}

void ms_prob_calib_problem(ms_prob_calib *c, ms_ga_problem *p)
{
    *p = (ms_ga_problem){ .n_genes = MS_CALIB_GENES, .lo = c->lo, .hi = c->hi, .eval = calib_eval, .ctx = c };
}

/* Nelder-Mead on the unit cube (genes scaled by their bounds), clamped to it. */
double ms_prob_calib_polish(const ms_prob_calib *c, const double *start, unsigned max_evals, double *out)
{
    enum { N = MS_CALIB_GENES };
    double x[N + 1][N], f[N + 1], fig[MS_CALIB_FIGURES];
    unsigned evals = 0;
#define EVAL(u, fv)                                                                  \
    do {                                                                             \
        double g_[N];                                                                \
        for (int k_ = 0; k_ < N; k_++) {                                             \
            double v_ = (u)[k_] < 0 ? 0 : ((u)[k_] > 1 ? 1 : (u)[k_]);               \
            (u)[k_] = v_;                                                            \
            g_[k_] = c->lo[k_] + v_ * (c->hi[k_] - c->lo[k_]);                       \
        }                                                                            \
        ms_prob_calib_figures(c, g_, fig, &(fv));                                    \
        (fv) = -(fv); /* minimise */                                                 \
        evals++;                                                                     \
    } while (0)
    for (int k = 0; k < N; k++)
        x[0][k] = (start[k] - c->lo[k]) / (c->hi[k] - c->lo[k]);
    EVAL(x[0], f[0]);
    for (int i = 1; i <= N; i++) {
        memcpy(x[i], x[0], sizeof x[0]);
        x[i][i - 1] += x[0][i - 1] < 0.5 ? 0.02 : -0.02;
        EVAL(x[i], f[i]);
    }
    while (evals + 2 <= max_evals) {
        /* order: best first */
        for (int i = 1; i <= N; i++)
            for (int j = i; j > 0 && f[j] < f[j - 1]; j--) {
                double t = f[j]; f[j] = f[j - 1]; f[j - 1] = t;
                double tx[N];
                memcpy(tx, x[j], sizeof tx); memcpy(x[j], x[j - 1], sizeof tx); memcpy(x[j - 1], tx, sizeof tx);
            }
        double cen[N] = {0}, xr[N], xe[N], xc[N], fr, fe, fc;
        for (int i = 0; i < N; i++)
            for (int k = 0; k < N; k++)
                cen[k] += x[i][k] / N;
        for (int k = 0; k < N; k++)
            xr[k] = cen[k] + (cen[k] - x[N][k]);
        EVAL(xr, fr);
        if (fr < f[0]) {
            for (int k = 0; k < N; k++)
                xe[k] = cen[k] + 2.0 * (cen[k] - x[N][k]);
            EVAL(xe, fe);
            if (fe < fr) { memcpy(x[N], xe, sizeof xe); f[N] = fe; }
            else { memcpy(x[N], xr, sizeof xr); f[N] = fr; }
        } else if (fr < f[N - 1]) {
            memcpy(x[N], xr, sizeof xr);
            f[N] = fr;
        } else {
            for (int k = 0; k < N; k++)
                xc[k] = cen[k] + 0.5 * (x[N][k] - cen[k]);
            EVAL(xc, fc);
            if (fc < f[N]) {
                memcpy(x[N], xc, sizeof xc);
                f[N] = fc;
            } else {
                for (int i = 1; i <= N && evals < max_evals; i++) {
                    for (int k = 0; k < N; k++)
                        x[i][k] = x[0][k] + 0.5 * (x[i][k] - x[0][k]);
                    EVAL(x[i], f[i]);
                }
            }
        }
    }
#undef EVAL
    int best = 0;
    for (int i = 1; i <= N; i++)
        if (f[i] < f[best])
            best = i;
    for (int k = 0; k < N; k++)
        out[k] = c->lo[k] + x[best][k] * (c->hi[k] - c->lo[k]);
    return -f[best];
}
