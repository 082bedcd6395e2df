/* ms_prob_turn.c - turning-radius GA problem (see ms_prob_turn.h). */
#include "ms_prob_turn.h"

#include <math.h>
#include <string.h>

const double ms_turn_gene_limit_a[MS_TURN_GENES] = {-20, -5, 15, 30, -18, -3, 13, 28};
const double ms_turn_gene_limit_b[MS_TURN_GENES] = {-30, -15, 5, 20, -28, -13, 3, 18};

static const char *const gene_names[MS_TURN_GENES] = {"L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4"};

#define GAUSS_CLAMP_DEG 27.0
#define RAD2DEG 57.29577951308232

const char *ms_turn_gene_name(unsigned k) { return k < MS_TURN_GENES ? gene_names[k] : "?"; }

double ms_prob_turn_biased(double b1, double radius_mm, double max_slip_deg)
{
    const double rn = (7000.0 - radius_mm) / 1000.0;
    const double an = (3.0 - max_slip_deg) / 2.0;
    return b1 * rn + (1.0 - b1) * an;
}

bool ms_prob_turn_init(ms_prob_turn *t, const ms_vehicle_params *vp, const ms_turn_opts *o,
                       ms_turn_fitness kind, double b1)
{
    memset(t, 0, sizeof *t);
    if (!vp || vp->n_axles != 4 || !(b1 >= 0.0 && b1 <= 1.0))
        return false;
    t->vp = vp;
    t->opts = *o;
    t->kind = kind;
    t->b1 = b1;
    t->b2 = 1.0 - b1;
    for (int k = 0; k < MS_TURN_GENES; k++) {
        const double a = ms_turn_gene_limit_a[k], b = ms_turn_gene_limit_b[k];
        t->lo[k] = a < b ? a : b;
        t->hi[k] = a < b ? b : a;
        t->grid[k] = 0.1;
    }
    t->cuts[0] = 2;
    t->cuts[1] = 4;
    t->cuts[2] = 6;
    return true;
}

void ms_prob_turn_mdeg(const double *genes, int32_t mdeg[MS_TURN_GENES])
{
    for (int k = 0; k < MS_TURN_GENES; k++)
        mdeg[k] = (int32_t)lround(genes[k] * 1000.0);
}

/* Magnitude range and sign of gene k. */
static void mag_range(const ms_prob_turn *t, unsigned k, double *mmin, double *mmax, double *sign)
{
    *sign = t->hi[k] <= 0.0 ? -1.0 : 1.0;
    const double a = fabs(t->lo[k]), b = fabs(t->hi[k]);
    *mmin = a < b ? a : b;
    *mmax = a < b ? b : a;
}

/* A grid value of gene k with magnitude in [m0, m1] (0.1 deg grid). */
static double draw_mag(const ms_prob_turn *t, unsigned k, ms_rng *rng, double m0, double m1)
{
    double mmin, mmax, sign;
    mag_range(t, k, &mmin, &mmax, &sign);
    if (m0 < mmin)
        m0 = mmin;
    if (m1 > mmax)
        m1 = mmax;
    const double i0 = ceil(m0 * 10.0 - 1e-9), i1 = floor(m1 * 10.0 + 1e-9);
    if (i1 < i0) /* cannot happen with Table 4.2; keep the nearest bound */
        return sign * (m0 <= mmin ? mmin : mmax);
    const double i = i0 + (double)ms_rng_below(rng, (uint64_t)(i1 - i0) + 1u);
    return sign * i / 10.0;
}

/* Outer gene k+4 redrawn below the inner's magnitude (one grid step below at most). */
static void redraw_outer(const ms_prob_turn *t, ms_rng *rng, double *g, unsigned axle)
{
    g[axle + 4] = draw_mag(t, axle + 4, rng, 0.0, fabs(g[axle]) - 0.1);
}

static void turn_init(void *ctx, ms_rng *rng, double *g)
{
    const ms_prob_turn *t = ctx;
    /* The thesis order: all inner genes... per axle, inner first then outer. */
    for (unsigned a = 0; a < 4; a++) {
        g[a] = draw_mag(t, a, rng, 0.0, 1e9);
        redraw_outer(t, rng, g, a);
    }
}

static void turn_repair(void *ctx, ms_rng *rng, double *g)
{
    const ms_prob_turn *t = ctx;
    for (unsigned a = 0; a < 4; a++)
        if (!(fabs(g[a + 4]) < fabs(g[a]) - 1e-9))
            redraw_outer(t, rng, g, a);
}

static void turn_reset(void *ctx, ms_rng *rng, double *g, uint32_t k)
{
    const ms_prob_turn *t = ctx;
    if (k < 4)
        g[k] = draw_mag(t, k, rng, fabs(g[k + 4]) + 0.1, 1e9);   /* inner above the outer */
    else
        g[k] = draw_mag(t, k, rng, 0.0, fabs(g[k - 4]) - 0.1);   /* outer below the inner */
}

static void turn_gauss(void *ctx, ms_rng *rng, double *g, uint32_t k)
{
    (void)ctx;
    const uint32_t other = k < 4 ? k + 4 : k - 4;
    const double sigma = fabs(g[k] - g[other]);
    double x = g[k] + sigma * ms_rng_normal(rng);
    if (x > GAUSS_CLAMP_DEG)
        x = GAUSS_CLAMP_DEG;
    if (x < -GAUSS_CLAMP_DEG)
        x = -GAUSS_CLAMP_DEG;
    g[k] = x; /* the engine clamps to the limits and snaps; repair restores the rule */
}

ms_turn_status ms_prob_turn_simulate(const ms_prob_turn *t, const double *genes, ms_trace *trace,
                                     ms_turn_result *res)
{
    int32_t mdeg[MS_TURN_GENES];
    ms_prob_turn_mdeg(genes, mdeg);
    return ms_turn_run_local(t->vp, &t->opts, mdeg, trace, res);
}

#define PEN_TRACE_N 64

static int turn_eval(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)seed; /* the turn is deterministic */
    const ms_prob_turn *t = ctx;
    ms_turn_result res;
    ms_trace tr;
    ms_trace_sample buf[PEN_TRACE_N];
    ms_trace *trp = NULL;
    if (t->kind == MS_TURN_FIT_PENALTY) {
        /* per-tire slip in the window: sample the run coarsely (steady state) */
        const double span = t->opts.duration_s;
        ms_trace_init(&tr, buf, PEN_TRACE_N, span / (PEN_TRACE_N - 2), 4);
        trp = &tr;
    }
    if (ms_prob_turn_simulate(t, g, trp, &res) != MS_TURN_OK || res.lost) {
        /* a turn that failed, spun out or left the model's range is infeasible */
        out->fitness = -1e9;
        out->violation = 1.0;
        return 0;
    }
    out->violation = 0.0;
    if (t->kind == MS_TURN_FIT_BIASED) {
        out->fitness = ms_prob_turn_biased(t->b1, res.radius_mm, res.max_slip_deg);
        return 0;
    }
    double amax[MS_TURN_GENES] = {0};
    for (size_t i = 0; i < tr.n; i++) {
        if (tr.buf[i].t_s < t->opts.window_start_s)
            continue;
        for (int w = 0; w < MS_TURN_GENES; w++) {
            const double a = fabs(tr.buf[i].slip_rad[w]) * RAD2DEG;
            amax[w] = a > amax[w] ? a : amax[w];
        }
    }
    double sum = 0.0;
    for (int w = 0; w < MS_TURN_GENES; w++)
        sum += amax[w] < 3.0 ? amax[w] : 1e6;
    out->fitness = 1.0 / (0.92 * res.radius_mm + 0.01 * sum);
    return 0;
}

void ms_prob_turn_problem(ms_prob_turn *t, ms_ga_problem *p)
{
    /* single point cuts after gene 2, 4 or 6; single station swaps k and k + 4 (METHOD.md 4) */
    *p = (ms_ga_problem){ .n_genes = MS_TURN_GENES, .lo = t->lo, .hi = t->hi, .grid = t->grid,
                          .init = turn_init, .repair = turn_repair, .reset_gene = turn_reset,
                          .gauss_gene = turn_gauss, .eval = turn_eval, .cut_points = t->cuts,
                          .n_cut_points = 3, .station_stride = 4, .ctx = t };
}
