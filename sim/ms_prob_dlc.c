/* ms_prob_dlc.c - lane-change GA problem (see ms_prob_dlc.h). */
#include "ms_prob_dlc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const gene_names[MS_DLC_GENES_MAX] = {"b1", "a1", "c1", "d1", "a2", "b2", "c2", "d2"};
/* Gene indices of the thesis's layout; with a free b1 every index is one higher and b1 is gene 0. */
enum { G_A1, G_C1, G_D1, G_A2, G_B2, G_C2, G_D2 };

const char *ms_dlc_gene_name(unsigned k) { return k < MS_DLC_GENES ? gene_names[k + 1] : "?"; }

const char *ms_dlc_gene_name_free_b1(unsigned k) { return k < MS_DLC_GENES_MAX ? gene_names[k] : "?"; }

void ms_prob_dlc_b1_range(const ms_dlc_opts *o, double *b1_lo, double *b1_hi)
{
    const double te = ms_dlc_course_entry_time_s(o);
    double lo = ceil((te - MS_DLC_B1_BEFORE_ENTRY_S) * 100.0 - 1e-9) / 100.0;
    double hi = floor((te + MS_DLC_B1_AFTER_ENTRY_S) * 100.0 + 1e-9) / 100.0;
    lo = lo < 0.5 ? 0.5 : (lo > 10.0 ? 10.0 : lo);
    hi = hi < lo ? lo : (hi > 10.0 ? 10.0 : hi);
    *b1_lo = lo;
    *b1_hi = hi;
}

ms_dlc_ranges ms_dlc_ranges_thesis(void)
{
    const ms_dlc_ranges r = {MS_LANE_A_MIN,      MS_LANE_A_MAX,      0.0,
                             MS_LANE_C_EXTRA_MAX, MS_LANE_D1_GAP_MIN, MS_LANE_D1_GAP_MAX,
                             MS_LANE_B2_GAP_MIN, MS_LANE_B2_GAP_MAX, MS_LANE_D2_GAP_MIN,
                             MS_LANE_D2_GAP_MAX};
    return r;
}

ms_dlc_ranges ms_dlc_ranges_wide(void)
{
    /* amplitudes: the thesis's [3, 4.2] deg gives at most ~11 % of L1's 29 deg at the first peak;
     * a down to 1.5 lets small corrections through and up to 8 gives up to ~30 % steering.
     * c - a from -1: the counter-steer may be smaller than the first peak.  Gaps: d1 - b1 up to
     * 1.5 s, b2 - d1 from 0.5 s (the return may start sooner), d2 - b2 from 0.2 s. */
    const ms_dlc_ranges r = {1.5, 8.0, -1.0, 2.0, 0.15, 1.5, 0.5, 2.5, 0.2, 1.5};
    return r;
}

static bool ranges_ok(const ms_dlc_ranges *r)
{
    const double v[10] = {r->a_min,      r->a_max,      r->c_extra_min, r->c_extra_max, r->d1_gap_min,
                          r->d1_gap_max, r->b2_gap_min, r->b2_gap_max,  r->d2_gap_min,  r->d2_gap_max};
    for (int k = 0; k < 10; k++)
        if (!isfinite(v[k]))
            return false;
    for (int k = 0; k < 10; k += 2)
        if (!(v[k] <= v[k + 1]))
            return false;
    /* every c = a + extra must stay an allowed amplitude */
    return r->a_min >= 0.0 && r->a_max <= MS_LANE_AMP_MAX_DEG && r->a_min + r->c_extra_min >= 0.0 &&
           r->a_max + r->c_extra_max <= MS_LANE_AMP_MAX_DEG && r->d1_gap_min >= 0.0 && r->b2_gap_min >= 0.0 &&
           r->d2_gap_min >= 0.0;
}

bool ms_prob_dlc_init_ex(ms_prob_dlc *d, const ms_vehicle_params *vp, const ms_dlc_opts *o,
                         const int32_t *angles_mdeg, double b1, bool free_b1, double b1_lo, double b1_hi,
                         const ms_dlc_ranges *ranges)
{
    memset(d, 0, sizeof *d);
    const ms_dlc_ranges r = ranges ? *ranges : ms_dlc_ranges_thesis();
    if (!vp || vp->n_axles < 2 || vp->n_axles > MS_MAX_AXLES || (!angles_mdeg && vp->n_axles != 4) || !(b1 >= 0.5 && b1 <= 10.0) || !ranges_ok(&r))
        return false;
    if (free_b1 && !(b1_lo >= 0.5 && b1_hi <= 10.0 && b1_lo <= b1_hi))
        return false;
    d->b1 = b1;
    d->free_b1 = free_b1;
    d->b1_lo = free_b1 ? b1_lo : b1;
    d->b1_hi = free_b1 ? b1_hi : b1;
    d->r = r;
    d->n_genes = free_b1 ? MS_DLC_GENES_MAX : MS_DLC_GENES;
    d->vp = vp;
    d->opts = *o;
    /* 2n values; the default is the 4-axle study's 8 */
    memcpy(d->angles_mdeg, angles_mdeg ? angles_mdeg : ms_dlc_default_angles_mdeg,
           2u * vp->n_axles * sizeof d->angles_mdeg[0]);
    const unsigned off = free_b1 ? 1u : 0u;
    double *lo = d->lo + off, *hi = d->hi + off;
    if (free_b1) {
        d->lo[0] = b1_lo;
        d->hi[0] = b1_hi;
    }
    lo[G_A1] = r.a_min;
    hi[G_A1] = r.a_max;
    lo[G_C1] = r.a_min + r.c_extra_min;
    hi[G_C1] = r.a_max + r.c_extra_max;
    lo[G_D1] = d->b1_lo + r.d1_gap_min;
    hi[G_D1] = d->b1_hi + r.d1_gap_max;
    lo[G_A2] = r.a_min;
    hi[G_A2] = r.a_max;
    lo[G_B2] = lo[G_D1] + r.b2_gap_min;
    hi[G_B2] = hi[G_D1] + r.b2_gap_max;
    lo[G_C2] = r.a_min + r.c_extra_min;
    hi[G_C2] = r.a_max + r.c_extra_max;
    lo[G_D2] = lo[G_B2] + r.d2_gap_min;
    hi[G_D2] = hi[G_B2] + r.d2_gap_max;
    for (unsigned k = 0; k < d->n_genes; k++)
        d->grid[k] = 0.01;
    return true;
}

bool ms_prob_dlc_init(ms_prob_dlc *d, const ms_vehicle_params *vp, const ms_dlc_opts *o,
                      const int32_t *angles_mdeg, double b1)
{
    return ms_prob_dlc_init_ex(d, vp, o, angles_mdeg, b1, false, b1, b1, NULL);
}

void ms_prob_dlc_params(const ms_prob_dlc *d, const double *genes, ms_lane_params *lp)
{
    const double *g = genes + (d->free_b1 ? 1 : 0);
    lp->a1 = g[G_A1];
    lp->b1 = d->free_b1 ? genes[0] : d->b1;
    lp->c1 = g[G_C1];
    lp->d1 = g[G_D1];
    lp->a2 = g[G_A2];
    lp->b2 = g[G_B2];
    lp->c2 = g[G_C2];
    lp->d2 = g[G_D2];
}

/* Gene k (of d's layout) by the construction rule from its predecessor in genes. */
static void draw_gene(const ms_prob_dlc *d, ms_rng *rng, double *genes, uint32_t k, const ms_ga_problem *p)
{
    const ms_dlc_ranges *r = &d->r;
    double base = 0.0, lo = 0.0, hi = 0.0;
    if (d->free_b1 && k == 0) {
        lo = d->b1_lo;
        hi = d->b1_hi;
    } else {
        const double *g = genes + (d->free_b1 ? 1 : 0);
        const double b1 = d->free_b1 ? genes[0] : d->b1;
        switch (k - (d->free_b1 ? 1u : 0u)) {
        case G_A1: case G_A2: base = 0.0; lo = r->a_min; hi = r->a_max; break;
        case G_C1: base = g[G_A1]; lo = r->c_extra_min; hi = r->c_extra_max; break;
        case G_D1: base = b1; lo = r->d1_gap_min; hi = r->d1_gap_max; break;
        case G_B2: base = g[G_D1]; lo = r->b2_gap_min; hi = r->b2_gap_max; break;
        case G_C2: base = g[G_A2]; lo = r->c_extra_min; hi = r->c_extra_max; break;
        default: base = g[G_B2]; lo = r->d2_gap_min; hi = r->d2_gap_max; break;
        }
    }
    /* U(lo, hi) rounded to 0.01 = a uniform grid point of the shifted range */
    genes[k] = ms_ga_uniform_grid(p, k, rng, base + lo, base + hi);
}

/* Genes of lp in d's layout. */
static void genes_of(const ms_prob_dlc *d, const ms_lane_params *lp, double *genes)
{
    double *g = genes + (d->free_b1 ? 1 : 0);
    if (d->free_b1)
        genes[0] = lp->b1;
    g[G_A1] = lp->a1;
    g[G_C1] = lp->c1;
    g[G_D1] = lp->d1;
    g[G_A2] = lp->a2;
    g[G_B2] = lp->b2;
    g[G_C2] = lp->c2;
    g[G_D2] = lp->d2;
}

bool ms_prob_dlc_seed(ms_prob_dlc *d, const ms_lane_params *lp)
{
    ms_lane_check why;
    if (!lp || !ms_lane_params_validate(lp, false, &why) || (!d->free_b1 && fabs(lp->b1 - d->b1) > 1e-9))
        return false;
    genes_of(d, lp, d->start);
    ms_lane_params sp = { 0.3, 0.15, 0.3, 0.15, 0.3, 0.15, 0.3, 0.15 };   /* amplitude deg, time s */
    genes_of(d, &sp, d->spread);
    for (unsigned k = 0; k < d->n_genes; k++) {
        const double lo = d->start[k] - d->spread[k], hi = d->start[k] + d->spread[k];
        if (lo < d->lo[k])
            d->lo[k] = floor(lo * 100.0) / 100.0;
        if (hi > d->hi[k])
            d->hi[k] = ceil(hi * 100.0) / 100.0;
        if (d->lo[k] < 0.0)
            d->lo[k] = 0.0;
    }
    d->seeded = true;
    d->n_init_ = 0;
    return true;
}

/* The seeded draw: start (first individual) or start + U(-spread, spread), on the grid, the
 * times in order. */
static void seeded_init(ms_prob_dlc *d, ms_rng *rng, double *g, const ms_ga_problem *p)
{
    const bool first = d->n_init_++ == 0;
    for (uint32_t k = 0; k < d->n_genes; k++) {
        double v = d->start[k] + (first ? 0.0 : (2.0 * ms_rng_uniform(rng) - 1.0) * d->spread[k]);
        v = round(v * 100.0) / 100.0;
        g[k] = v < d->lo[k] ? d->lo[k] : v > d->hi[k] ? d->hi[k] : v;
    }
    (void)p;
    double *t = g + (d->free_b1 ? 1 : 0);
    const double b1 = d->free_b1 ? g[0] : d->b1;
    if (t[G_D1] < b1)
        t[G_D1] = b1;
    if (t[G_B2] < t[G_D1])
        t[G_B2] = t[G_D1];
    if (t[G_D2] < t[G_B2])
        t[G_D2] = t[G_B2];
}

static void dlc_init(void *ctx, ms_rng *rng, double *g)
{
    ms_prob_dlc *d = ctx;
    ms_ga_problem p;
    ms_prob_dlc_problem(d, &p);
    if (d->seeded) {
        seeded_init(d, rng, g, &p);
        return;
    }
    for (uint32_t k = 0; k < d->n_genes; k++)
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
    /* single station pairs (a1, a2), (c1, b2), (d1, c2) by position (with a free b1:
     * (b1, a2), (a1, b2), ...); the thesis used single point */
    *p = (ms_ga_problem){ .n_genes = d->n_genes, .lo = d->lo, .hi = d->hi, .grid = d->grid, .init = dlc_init,
                          .reset_gene = dlc_reset, .eval = dlc_eval, .station_stride = 3, .ctx = d };
}

void ms_prob_dlc_saved_genes(const ms_prob_dlc *d, const double *genes, int decimals, double *saved)
{
    for (unsigned k = 0; k < d->n_genes; k++) {
        char buf[64];
        snprintf(buf, sizeof buf, "%.*f", decimals, genes[k]);
        saved[k] = strtod(buf, NULL);
    }
}

bool ms_prob_dlc_replay(const ms_prob_dlc *d, const double *genes, int decimals, ms_trace *trace,
                        ms_dlc_replay *out)
{
    memset(out->genes, 0, sizeof out->genes);
    ms_prob_dlc_saved_genes(d, genes, decimals, out->genes);
    ms_prob_dlc rd = *d;
    rd.opts.stop_after_course = false; /* the whole run, as steersim dlc replays it */
    out->status = ms_prob_dlc_simulate(&rd, out->genes, trace, &out->res);
    out->passed = out->status == MS_DLC_OK && out->res.passed && out->res.cost_mm == 0.0 &&
                  out->res.cost.have_clearance && out->res.cost.min_clearance_mm >= d->margin_mm;
    return out->passed;
}

/* objective of the polish (minimised; 0 = a clean pass with the margin) from a lane change's status and
 * result; a run the maneuver refuses or that broke off is worse than any */
static double objective_of(const ms_prob_dlc *d, ms_dlc_status st, const ms_dlc_result *res)
{
    if (st != MS_DLC_OK)
        return 1e12;
    double f = res->cost_mm;
    if (d->margin_mm > 0.0) {
        const double clear = res->cost.have_clearance ? res->cost.min_clearance_mm : -1e6;
        if (clear < d->margin_mm)
            f += d->margin_mm - clear;
    }
    return f;
}

/* The polish's state: its lane changes and the last replay (of the genes as saved). */
typedef struct {
    const ms_prob_dlc *d;
    unsigned evals, max_evals;
    bool have_rep;
    ms_dlc_replay rep;
} polish_run;

/* the objective at x (clamped to d's bounds first), one lane change on d's options */
static double polish_cost(polish_run *pr, double *x)
{
    const ms_prob_dlc *d = pr->d;
    for (unsigned k = 0; k < d->n_genes; k++)
        x[k] = x[k] < d->lo[k] ? d->lo[k] : (x[k] > d->hi[k] ? d->hi[k] : x[k]);
    ms_dlc_result res;
    pr->evals++;
    const ms_dlc_status st = ms_prob_dlc_simulate(d, x, NULL, &res);
    return objective_of(d, st, &res);
}

/* x's saved form replayed (one lane change) into pr->rep; the replay's objective, 0 only for a pass */
static double polish_replay(polish_run *pr, const double *x)
{
    pr->evals++;
    pr->have_rep = true;
    if (ms_prob_dlc_replay(pr->d, x, MS_DLC_POLISH_DECIMALS, NULL, &pr->rep))
        return 0.0;
    const double f = objective_of(pr->d, pr->rep.status, &pr->rep.res);
    /* cost 0 with the margin but no pass (the course not completed): no better than a refused run */
    return f > 0.0 ? f : 1e12;
}

/* Would the search stop at x with objective *f?  An objective of 0 is only believed when x's replay as
 * saved passes; otherwise *f becomes the replay's objective and the search goes on.  Without room for
 * both this replay and the final one the final replay decides. */
static bool polish_stop(polish_run *pr, const double *x, double *f)
{
    if (*f > 0.0)
        return false;
    if (pr->evals + 2 > pr->max_evals)
        return true;
    if (pr->have_rep && pr->rep.passed) {
        /* the point already replayed (only a pass ends the search with an objective of 0) */
        double saved[MS_DLC_GENES_MAX];
        ms_prob_dlc_saved_genes(pr->d, x, MS_DLC_POLISH_DECIMALS, saved);
        if (memcmp(saved, pr->rep.genes, pr->d->n_genes * sizeof saved[0]) == 0)
            return true;
    }
    *f = polish_replay(pr, x);
    return *f <= 0.0;
}

unsigned ms_prob_dlc_polish_replay(const ms_prob_dlc *d, const double *start, unsigned max_evals,
                                   ms_dlc_replay *rep)
{
    enum { NMAX = MS_DLC_GENES_MAX, ITER_MAX = 600 };
    const unsigned n = d->n_genes;
    double x[NMAX + 1][NMAX], f[NMAX + 1], best[NMAX];
    polish_run pr = { .d = d, .max_evals = max_evals };
    const unsigned budget = max_evals ? max_evals - 1 : 0; /* one kept for the final replay */
    memcpy(best, start, n * sizeof best[0]);
    double fbest = polish_cost(&pr, best);
    for (unsigned rs = 0; !polish_stop(&pr, best, &fbest) && pr.evals + n + 2 <= budget; rs++) {
        const double step = (rs % 2) ? 0.05 : 0.2;
        for (unsigned i = 0; i <= n; i++) {
            memcpy(x[i], best, n * sizeof best[0]);
            if (i)
                x[i][i - 1] += x[i][i - 1] + step <= d->hi[i - 1] ? step : -step;
            f[i] = i ? polish_cost(&pr, x[i]) : fbest;
        }
        for (unsigned it = 0; it < ITER_MAX && pr.evals + 2 <= budget; it++) {
            /* insertion sort: best first */
            for (unsigned i = 1; i <= n; i++)
                for (unsigned j = i; j > 0 && f[j] < f[j - 1]; j--) {
                    const double t = f[j];
                    f[j] = f[j - 1];
                    f[j - 1] = t;
                    double tx[NMAX];
                    memcpy(tx, x[j], sizeof tx);
                    memcpy(x[j], x[j - 1], sizeof tx);
                    memcpy(x[j - 1], tx, sizeof tx);
                }
            if (f[0] <= 0.0) {
                if (polish_stop(&pr, x[0], &f[0]))
                    break;
                continue; /* its replay failed: sort again with its replay's objective */
            }
            double cen[NMAX] = {0}, xr[NMAX];
            for (unsigned i = 0; i < n; i++)
                for (unsigned k = 0; k < n; k++)
                    cen[k] += x[i][k] / n;
            for (unsigned k = 0; k < n; k++)
                xr[k] = cen[k] + (cen[k] - x[n][k]);
            const double fr = polish_cost(&pr, xr);
            if (fr < f[0]) {
                double xe[NMAX];
                for (unsigned k = 0; k < n; k++)
                    xe[k] = cen[k] + 2.0 * (cen[k] - x[n][k]);
                const double fe = polish_cost(&pr, xe);
                memcpy(x[n], fe < fr ? xe : xr, sizeof xe);
                f[n] = fe < fr ? fe : fr;
            } else if (fr < f[n - 1]) {
                memcpy(x[n], xr, sizeof xr);
                f[n] = fr;
            } else {
                double xc[NMAX];
                for (unsigned k = 0; k < n; k++)
                    xc[k] = cen[k] + 0.5 * (x[n][k] - cen[k]);
                const double fc = polish_cost(&pr, xc);
                if (fc < f[n]) {
                    memcpy(x[n], xc, sizeof xc);
                    f[n] = fc;
                } else {
                    for (unsigned i = 1; i <= n && pr.evals < budget; i++) {
                        for (unsigned k = 0; k < n; k++)
                            x[i][k] = x[0][k] + 0.5 * (x[i][k] - x[0][k]);
                        f[i] = polish_cost(&pr, x[i]);
                    }
                }
            }
        }
        for (unsigned i = 0; i <= n; i++)
            if (f[i] < fbest) {
                fbest = f[i];
                memcpy(best, x[i], n * sizeof best[0]);
            }
    }
    /* the printed 6 decimals are what a user re-runs: the verdict is their replay's (the last replay
     * when it was of exactly these genes) */
    double saved[NMAX];
    ms_prob_dlc_saved_genes(d, best, MS_DLC_POLISH_DECIMALS, saved);
    if (!pr.have_rep || memcmp(saved, pr.rep.genes, n * sizeof saved[0]) != 0)
        (void)polish_replay(&pr, best);
    *rep = pr.rep;
    return pr.evals;
}

unsigned ms_prob_dlc_polish(const ms_prob_dlc *d, const double *start, unsigned max_evals, double *out,
                            double *cost_mm)
{
    ms_dlc_replay rep;
    const unsigned e = ms_prob_dlc_polish_replay(d, start, max_evals, &rep);
    memcpy(out, rep.genes, d->n_genes * sizeof out[0]);
    *cost_mm = rep.status == MS_DLC_OK ? rep.res.cost_mm : 1e12;
    return e;
}

unsigned ms_prob_dlc_conclude(const ms_prob_dlc *d, const double *ga_best, double ga_fitness,
                              unsigned polish_budget, ms_dlc_replay *rep, bool *refined)
{
    *refined = false;
    if (ga_fitness >= 0.0 && ms_prob_dlc_replay(d, ga_best, MS_DLC_GRID_DECIMALS, NULL, rep))
        return 0;
    if (polish_budget == 0) {
        if (ga_fitness < 0.0)
            (void)ms_prob_dlc_replay(d, ga_best, MS_DLC_GRID_DECIMALS, NULL, rep);
        return 0;
    }
    *refined = true;
    return ms_prob_dlc_polish_replay(d, ga_best, polish_budget, rep);
}
