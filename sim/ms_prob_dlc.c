/* ms_prob_dlc.c - lane-change GA problem (see ms_prob_dlc.h). */
#include "ms_prob_dlc.h"

#include <string.h>

static const char *const gene_names[MS_DLC_GENES] = {"a1", "c1", "d1", "a2", "b2", "c2", "d2"};
enum { G_A1, G_C1, G_D1, G_A2, G_B2, G_C2, G_D2 };

const char *ms_dlc_gene_name(unsigned k) { return k < MS_DLC_GENES ? gene_names[k] : "?"; }

bool ms_prob_dlc_init(ms_prob_dlc *d, const ms_vehicle_params *vp, const ms_dlc_opts *o,
                      const int32_t *angles_mdeg, double b1)
{
    memset(d, 0, sizeof *d);
    if (!vp || vp->n_axles != 4 || !(b1 >= 0.5 && b1 <= 10.0))
        return false;
    d->b1 = b1;
    d->vp = vp;
    d->opts = *o;
    memcpy(d->angles_mdeg, angles_mdeg ? angles_mdeg : ms_dlc_default_angles_mdeg, sizeof d->angles_mdeg);
    d->lo[G_A1] = MS_LANE_A_MIN;
    d->hi[G_A1] = MS_LANE_A_MAX;
    d->lo[G_C1] = MS_LANE_A_MIN;
    d->hi[G_C1] = MS_LANE_A_MAX + MS_LANE_C_EXTRA_MAX;
    d->lo[G_D1] = b1 + MS_LANE_D1_GAP_MIN;
    d->hi[G_D1] = b1 + MS_LANE_D1_GAP_MAX;
    d->lo[G_A2] = MS_LANE_A_MIN;
    d->hi[G_A2] = MS_LANE_A_MAX;
    d->lo[G_B2] = d->lo[G_D1] + MS_LANE_B2_GAP_MIN;
    d->hi[G_B2] = d->hi[G_D1] + MS_LANE_B2_GAP_MAX;
    d->lo[G_C2] = MS_LANE_A_MIN;
    d->hi[G_C2] = MS_LANE_A_MAX + MS_LANE_C_EXTRA_MAX;
    d->lo[G_D2] = d->lo[G_B2] + MS_LANE_D2_GAP_MIN;
    d->hi[G_D2] = d->hi[G_B2] + MS_LANE_D2_GAP_MAX;
    for (int k = 0; k < MS_DLC_GENES; k++)
        d->grid[k] = 0.01;
    return true;
}

void ms_prob_dlc_params(const ms_prob_dlc *d, const double *g, ms_lane_params *lp)
{
    lp->a1 = g[G_A1];
    lp->b1 = d->b1;
    lp->c1 = g[G_C1];
    lp->d1 = g[G_D1];
    lp->a2 = g[G_A2];
    lp->b2 = g[G_B2];
    lp->c2 = g[G_C2];
    lp->d2 = g[G_D2];
}

/* Gene k by the construction rule from its predecessor in g. */
static void draw_gene(const ms_prob_dlc *d, ms_rng *rng, double *g, uint32_t k, const ms_ga_problem *p)
{
    double base = 0.0, lo = 0.0, hi = 0.0;
    switch (k) {
    case G_A1: case G_A2: base = 0.0; lo = MS_LANE_A_MIN; hi = MS_LANE_A_MAX; break;
    case G_C1: base = g[G_A1]; lo = 0.0; hi = MS_LANE_C_EXTRA_MAX; break;
    case G_D1: base = d->b1; lo = MS_LANE_D1_GAP_MIN; hi = MS_LANE_D1_GAP_MAX; break;
    case G_B2: base = g[G_D1]; lo = MS_LANE_B2_GAP_MIN; hi = MS_LANE_B2_GAP_MAX; break;
    case G_C2: base = g[G_A2]; lo = 0.0; hi = MS_LANE_C_EXTRA_MAX; break;
    default: base = g[G_B2]; lo = MS_LANE_D2_GAP_MIN; hi = MS_LANE_D2_GAP_MAX; break;
    }
    /* U(lo, hi) rounded to 0.01 = a uniform grid point of the shifted range */
    g[k] = ms_ga_uniform_grid(p, k, rng, base + lo, base + hi);
}

static void dlc_init(void *ctx, ms_rng *rng, double *g)
{
    ms_prob_dlc *d = ctx;
    ms_ga_problem p;
    ms_prob_dlc_problem(d, &p);
    for (uint32_t k = 0; k < MS_DLC_GENES; k++)
        draw_gene(d, rng, g, k, &p);
}

static void dlc_reset(void *ctx, ms_rng *rng, double *g, uint32_t k)
{
    ms_prob_dlc *d = ctx;
    ms_ga_problem p;
    ms_prob_dlc_problem(d, &p);
    draw_gene(d, rng, g, k, &p);
}

ms_dlc_status ms_prob_dlc_simulate(const ms_prob_dlc *d, const double *genes, ms_trace *trace,
                                   ms_dlc_result *res)
{
    ms_lane_params lp;
    ms_prob_dlc_params(d, genes, &lp);
    return ms_dlc_run_local(d->vp, &d->opts, &lp, d->angles_mdeg, trace, res);
}

static int dlc_eval(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)seed;
    const ms_prob_dlc *d = ctx;
    ms_dlc_result res;
    const ms_dlc_status st = ms_prob_dlc_simulate(d, g, NULL, &res);
    out->violation = 0.0;
    if (st == MS_DLC_OK) {
        out->fitness = -res.cost_mm;
    } else if (st == MS_DLC_E_MODEL || st == MS_DLC_E_PROVIDER) {
        /* a run that broke off mid-way (e.g. the model left its range) is worse than any
         * completed one: its partial cost plus a large constant */
        out->fitness = -res.cost_mm - 1e9;
    } else {
        out->fitness = -1e12;
        out->violation = 1.0; /* parameters the maneuver refuses */
    }
    return 0;
}

void ms_prob_dlc_problem(ms_prob_dlc *d, ms_ga_problem *p)
{
    memset(p, 0, sizeof *p);
    p->n_genes = MS_DLC_GENES;
    p->lo = d->lo;
    p->hi = d->hi;
    p->grid = d->grid;
    p->init = dlc_init;
    p->reset_gene = dlc_reset;
    p->eval = dlc_eval;
    p->station_stride = 3; /* pairs (a1, a2), (c1, b2), (d1, c2) by position; the thesis used single point */
    p->ctx = d;
}
