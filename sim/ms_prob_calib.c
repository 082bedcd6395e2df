/* ms_prob_calib.c - calibration problem (see ms_prob_calib.h). */
#include "ms_prob_calib.h"

#include <math.h>
#include <string.h>

#include "ms_cfgfile.h"

const double ms_calib_target[MS_CALIB_FIGURES] = {7432.84, 4.6, 0.202, 3.658};
const double ms_calib_scale[MS_CALIB_FIGURES] = {1.0, 0.01, 0.001, 0.01};

static const char *const gene_names[MS_CALIB_GENES] = {"track_m", "axle_x_scale", "tire.lky",
                                                       "cog_height_m", "roll_stiffness_nm_per_rad"};
static const char *const fig_names[MS_CALIB_FIGURES] = {"radius_mm", "max_slip_deg", "lat_acc_body_g",
                                                        "roll_deg"};
/* Bounds: docs/model.md's plausible ranges for the reference vehicle's class; the axle
 * layout within +-10 % of the MROLE 8x8's. */
static const double glo[MS_CALIB_GENES] = {2.30, 0.90, 0.70, 1.10, 4.0e5};
static const double ghi[MS_CALIB_GENES] = {2.50, 1.10, 1.30, 1.60, 1.2e6};

const char *ms_calib_gene_name(unsigned k) { return k < MS_CALIB_GENES ? gene_names[k] : "?"; }
const char *ms_calib_figure_name(unsigned i) { return i < MS_CALIB_FIGURES ? fig_names[i] : "?"; }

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
    /* the axle positions scale about the CoG, relative to the base vehicle's */
    for (unsigned a = 0; a < out->n_axles; a++) {
        out->axle[a].track_m = (ms_real)g[0];
        out->axle[a].x_m = (ms_real)((double)c->base.axle[a].x_m * g[1]);
    }
    out->tire.lky = (ms_real)g[2];
    out->cog_height_m = (ms_real)g[3];
    out->roll_stiffness_nm_per_rad = (ms_real)g[4];
}

void ms_prob_calib_current(const ms_prob_calib *c, double *g)
{
    g[0] = (double)c->base.axle[0].track_m;
    g[1] = 1.0;
    g[2] = (double)c->base.tire.lky;
    g[3] = (double)c->base.cog_height_m;
    g[4] = (double)c->base.roll_stiffness_nm_per_rad;
}

ms_turn_status ms_prob_calib_figures(const ms_prob_calib *c, const double *g, double *fig, double *fitness)
{
    ms_vehicle_params vp;
    ms_prob_calib_apply(c, g, &vp);
    ms_turn_result res;
    const ms_turn_status st = ms_turn_run_local(&vp, &c->opts, ms_maxangles_original.thesis_mdeg, NULL, &res);
    if (st != MS_TURN_OK || res.lost) {
        /* a failed run, or one that spun out or left the model's range: no figures */
        *fitness = -1e12;
        return st != MS_TURN_OK ? st : MS_TURN_E_MODEL;
    }
    fig[0] = res.radius_mm;
    fig[1] = res.max_slip_deg;
    fig[2] = fabs(res.lat_acc_body_g);
    fig[3] = fabs(res.roll_deg);
    double s = 0.0;
    for (int i = 0; i < MS_CALIB_FIGURES; i++) {
        const double r = (fig[i] - ms_calib_target[i]) / ms_calib_scale[i];
        s += r * r;
    }
    *fitness = -s;
    return st;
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
