/* ms_prob_axles.c - axle-position GA problem (see ms_prob_axles.h). */
#include "ms_prob_axles.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const pos_names[MS_AXLES_N] = {"x1_m", "x2_m", "x3_m", "x4_m"};

const char *ms_axles_gene_name_fixed(unsigned k) { return k < MS_AXLES_N ? pos_names[k] : "?"; }

const char *ms_axles_gene_name_angles(unsigned k)
{
    return k < MS_TURN_GENES ? ms_turn_gene_name(k) : ms_axles_gene_name_fixed(k - MS_TURN_GENES);
}

static bool in_range(double v, double lo, double hi) { return isfinite(v) && v >= lo && v <= hi; }

int ms_prob_axles_init(ms_prob_axles *x, const ms_vehicle_params *vp, const ms_turn_opts *o, double b1,
                       const int32_t *fixed_mdeg, const ms_axles_bounds *bo, char *err, size_t errlen)
{
    memset(x, 0, sizeof *x);
    if (!vp || vp->n_axles != MS_AXLES_N) {
        snprintf(err, errlen, "n_axles = %u (allowed: 4: the turn and lane-change problems are written for 4 axles)",
                 vp ? (unsigned)vp->n_axles : 0u);
        return -1;
    }
    if (!ms_prob_turn_init(&x->t, vp, o, MS_TURN_FIT_BIASED, b1)) {
        snprintf(err, errlen, "bias b1 = %g (allowed: 0 .. 1)", b1);
        return -1;
    }
    const struct { const char *name; double v; } chk[3] = {
        {"overhang_front_m", bo->overhang_front_m}, {"overhang_rear_m", bo->overhang_rear_m},
        {"wheel_gap_m", bo->wheel_gap_m}};
    for (int i = 0; i < 3; i++)
        if (!in_range(chk[i].v, 0.0, 10.0)) {
            snprintf(err, errlen, "%s = %g (allowed: 0 .. 10 m)", chk[i].name, chk[i].v);
            return -1;
        }
    x->base = vp;
    x->b = *bo;
    const double r = (double)vp->tire.unloaded_radius_m;
    const double front = (double)vp->body_front_m - bo->overhang_front_m - r;
    const double rear = (double)vp->body_rear_m - bo->overhang_rear_m - r;
    const double s = 2.0 * r + bo->wheel_gap_m;
    /* whole millimetres, inward: the limits down, the spacing up */
    x->front_mm = (int64_t)floor(front * 1000.0 + 1e-6);
    x->rear_mm = -(int64_t)floor(rear * 1000.0 + 1e-6);
    x->spacing_mm = (int64_t)ceil(s * 1000.0 - 1e-6);
    const int64_t n1 = MS_AXLES_N - 1;
    if (x->front_mm < 1 || x->rear_mm > -1 || x->front_mm - x->rear_mm < n1 * x->spacing_mm) {
        snprintf(err, errlen,
                 "wheel_gap_m = %g, overhang_front_m = %g, overhang_rear_m = %g: the 4 axles need %.3f m (3 spacings of %.3f m = tire diameter %.3f m + gap) but "
                 "the hull leaves the wheel centres %.3f m ahead of the CoG (body_front_m %g - overhang_front_m %g - "
                 "tire radius %g) to %.3f m behind it (body_rear_m %g - overhang_rear_m %g - tire radius %g); allowed: "
                 "a spacing that fits, with the CoG between the first and the last axle",
                 bo->wheel_gap_m, bo->overhang_front_m, bo->overhang_rear_m, 3.0 * s, s, 2.0 * r, front, (double)vp->body_front_m, bo->overhang_front_m, r,
                 rear, (double)vp->body_rear_m, bo->overhang_rear_m, r);
        return -1;
    }
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        x->lo_mm[k] = x->rear_mm + (n1 - (int64_t)k) * x->spacing_mm;
        x->hi_mm[k] = x->front_mm - (int64_t)k * x->spacing_mm;
    }
    if (x->lo_mm[0] < 1)
        x->lo_mm[0] = 1;
    if (x->hi_mm[n1] > -1)
        x->hi_mm[n1] = -1;
    x->fixed_angles = fixed_mdeg != NULL;
    if (fixed_mdeg)
        memcpy(x->angles_mdeg, fixed_mdeg, sizeof x->angles_mdeg);
    x->pos0 = x->fixed_angles ? 0u : MS_TURN_GENES;
    x->n_genes = x->pos0 + MS_AXLES_N;
    ms_prob_turn_problem(&x->t, &x->turn_p);
    for (unsigned k = 0; k < x->pos0; k++) {
        x->lo[k] = x->t.lo[k];
        x->hi[k] = x->t.hi[k];
        x->grid[k] = x->t.grid[k];
    }
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        x->lo[x->pos0 + k] = (double)x->lo_mm[k] * MS_AXLES_GRID_M;
        x->hi[x->pos0 + k] = (double)x->hi_mm[k] * MS_AXLES_GRID_M;
        x->grid[x->pos0 + k] = MS_AXLES_GRID_M;
    }
    /* single point: the turn problem's cuts (after gene 2, 4, 6), then between the angles and the
     * positions and between the front and the rear pair of axles; positions alone: any cut */
    if (!x->fixed_angles) {
        const uint32_t c[5] = {2, 4, 6, 8, 10};
        memcpy(x->cuts, c, sizeof c);
        x->n_cuts = 5;
    }
    return 0;
}

void ms_prob_axles_positions(const ms_prob_axles *x, const double *genes, double pos_m[MS_AXLES_N])
{
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        pos_m[k] = genes[x->pos0 + k];
}

void ms_prob_axles_mdeg(const ms_prob_axles *x, const double *genes, int32_t mdeg[MS_TURN_GENES])
{
    if (x->fixed_angles)
        memcpy(mdeg, x->angles_mdeg, MS_TURN_GENES * sizeof *mdeg);
    else
        ms_prob_turn_mdeg(genes, mdeg);
}

void ms_prob_axles_genes(const ms_prob_axles *x, const double pos_m[MS_AXLES_N], const double *angles_deg,
                         double *genes)
{
    for (unsigned k = 0; k < x->pos0; k++)
        genes[k] = angles_deg[k];
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        genes[x->pos0 + k] = pos_m[k];
}

void ms_prob_axles_repair_positions(const ms_prob_axles *x, double pos_m[MS_AXLES_N])
{
    int64_t mm[MS_AXLES_N];
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        mm[k] = isfinite(pos_m[k]) ? (int64_t)llround(fmax(fmin(pos_m[k], 100.0), -100.0) * 1000.0) : 0;
    /* sort front to rear (insertion sort of 4: bounded) */
    for (unsigned i = 1; i < MS_AXLES_N; i++)
        for (unsigned j = i; j > 0 && mm[j] > mm[j - 1]; j--) {
            const int64_t t = mm[j];
            mm[j] = mm[j - 1];
            mm[j - 1] = t;
        }
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        if (mm[k] < x->lo_mm[k])
            mm[k] = x->lo_mm[k];
        if (mm[k] > x->hi_mm[k])
            mm[k] = x->hi_mm[k];
        /* the front neighbour is >= its own lower bound, so this stays >= lo_mm[k] */
        if (k > 0 && mm[k] > mm[k - 1] - x->spacing_mm)
            mm[k] = mm[k - 1] - x->spacing_mm;
    }
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        pos_m[k] = (double)mm[k] * MS_AXLES_GRID_M;
}

void ms_prob_axles_range(const ms_prob_axles *x, const double pos_m[MS_AXLES_N], unsigned k, double *lo_m,
                         double *hi_m)
{
    /* whole millimetres, the genes' representation (mm * grid): a bound equal to a position is equal */
    int64_t lo = x->lo_mm[k], hi = x->hi_mm[k];
    if (k > 0 && isfinite(pos_m[k - 1])) {
        const int64_t h = (int64_t)llround(pos_m[k - 1] * 1000.0) - x->spacing_mm;
        hi = h < hi ? h : hi;
    }
    if (k + 1 < MS_AXLES_N && isfinite(pos_m[k + 1])) {
        const int64_t l = (int64_t)llround(pos_m[k + 1] * 1000.0) + x->spacing_mm;
        lo = l > lo ? l : lo;
    }
    *lo_m = (double)lo * MS_AXLES_GRID_M;
    *hi_m = (double)hi * MS_AXLES_GRID_M;
}

void ms_prob_axles_vehicle(const ms_prob_axles *x, const double pos_m[MS_AXLES_N], ms_vehicle_params *out)
{
    const ms_vehicle_params *b = x->base;
    *out = *b;
    double mu = 0.0, s_old = 0.0, s_new = 0.0, d_unsprung = 0.0;
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        const double m = (double)b->axle[k].unsprung_mass_kg, x0 = (double)b->axle[k].x_m, x1 = pos_m[k];
        mu += m;
        s_old += m * x0;
        s_new += m * x1;
        d_unsprung += m * (x1 * x1 - x0 * x0);
        out->axle[k].x_m = (ms_real)x1;
    }
    /* the sprung mass sits where the whole CoG stays at the origin: at -sum(m_u x) / m_s */
    const double ms_ = (double)b->mass_kg - mu;
    const double xs_old = -s_old / ms_, xs_new = -s_new / ms_;
    const double d_iz = d_unsprung + ms_ * (xs_new * xs_new - xs_old * xs_old);
    out->yaw_inertia_kgm2 = (ms_real)((double)b->yaw_inertia_kgm2 + d_iz);
}

/* An individual's vehicle and maximum angles. */
static void individual(const ms_prob_axles *x, const double *genes, ms_vehicle_params *vp, int32_t *mdeg)
{
    double pos[MS_AXLES_N];
    ms_prob_axles_positions(x, genes, pos);
    ms_prob_axles_mdeg(x, genes, mdeg);
    ms_prob_axles_vehicle(x, pos, vp);
}

ms_turn_status ms_prob_axles_simulate(const ms_prob_axles *x, const double *genes, ms_trace *trace,
                                      ms_turn_result *res)
{
    int32_t mdeg[MS_TURN_GENES];
    ms_vehicle_params vp;
    individual(x, genes, &vp, mdeg);
    return ms_turn_run_local(&vp, &x->t.opts, mdeg, trace, res);
}

/* ---- GA hooks ------------------------------------------------------------------------------- */

static void axles_repair(void *ctx, ms_rng *rng, double *g)
{
    const ms_prob_axles *x = ctx;
    if (!x->fixed_angles)
        x->turn_p.repair(x->turn_p.ctx, rng, g);
    ms_prob_axles_repair_positions(x, g + x->pos0);
}

static void axles_init(void *ctx, ms_rng *rng, double *g)
{
    const ms_prob_axles *x = ctx;
    if (!x->fixed_angles)
        x->turn_p.init(x->turn_p.ctx, rng, g);
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        g[x->pos0 + k] = (double)(x->lo_mm[k] + (int64_t)ms_rng_below(rng, (uint64_t)(x->hi_mm[k] - x->lo_mm[k]) + 1u)) *
                         MS_AXLES_GRID_M;
    ms_prob_axles_repair_positions(x, g + x->pos0);
}

static void axles_reset(void *ctx, ms_rng *rng, double *g, uint32_t k)
{
    const ms_prob_axles *x = ctx;
    if (k < x->pos0) {
        x->turn_p.reset_gene(x->turn_p.ctx, rng, g, k);
        return;
    }
    /* a position redrawn on the grid inside the range the others leave it (order and spacing kept) */
    double lo, hi;
    ms_prob_axles_range(x, g + x->pos0, k - x->pos0, &lo, &hi);
    const int64_t a = (int64_t)ceil(lo * 1000.0 - 1e-6), b = (int64_t)floor(hi * 1000.0 + 1e-6);
    if (b >= a)
        g[k] = (double)(a + (int64_t)ms_rng_below(rng, (uint64_t)(b - a) + 1u)) * MS_AXLES_GRID_M;
}

static void axles_gauss(void *ctx, ms_rng *rng, double *g, uint32_t k)
{
    const ms_prob_axles *x = ctx;
    if (k < x->pos0) {
        x->turn_p.gauss_gene(x->turn_p.ctx, rng, g, k);
        return;
    }
    g[k] += (x->hi[k] - x->lo[k]) / 10.0 * ms_rng_normal(rng); /* the engine's default sigma; repair follows */
}

void ms_prob_axles_set_dlc_check(ms_prob_axles *x, const ms_lane_params *lp, const ms_dlc_opts *o)
{
    x->dlc_check = true;
    x->dlc_lp = *lp;
    x->dlc_opts = *o;
}

#define DLC_MODEL_ERROR_VIOLATION 10.0

static int axles_eval(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)seed; /* the turn and the lane change are deterministic */
    const ms_prob_axles *x = ctx;
    ms_turn_result res;
    if (ms_prob_axles_simulate(x, g, NULL, &res) != MS_TURN_OK || res.lost) {
        /* a layout the model refuses, a turn that failed or spun out: infeasible */
        out->fitness = -1e9;
        out->violation = 1.0;
        return 0;
    }
    out->violation = 0.0;
    out->fitness = ms_prob_turn_biased(x->t.b1, res.radius_mm, res.max_slip_deg);
    if (x->dlc_check) {
        int32_t mdeg[MS_TURN_GENES];
        ms_vehicle_params vp;
        individual(x, g, &vp, mdeg);
        ms_dlc_result dr;
        if (ms_dlc_run_local(&vp, &x->dlc_opts, &x->dlc_lp, mdeg, NULL, &dr) != MS_DLC_OK)
            out->violation = DLC_MODEL_ERROR_VIOLATION;
        else if (dr.cost_mm > 0.0)
            out->violation = dr.cost_mm / 1000.0;
    }
    return 0;
}

void ms_prob_axles_problem(ms_prob_axles *x, ms_ga_problem *p)
{
    ms_prob_turn_problem(&x->t, &x->turn_p); /* the turn hooks bound to this x's turn problem */
    *p = (ms_ga_problem){ .n_genes = x->n_genes, .lo = x->lo, .hi = x->hi, .grid = x->grid,
                          .init = axles_init, .repair = axles_repair, .reset_gene = axles_reset,
                          .gauss_gene = axles_gauss, .eval = axles_eval,
                          .cut_points = x->n_cuts ? x->cuts : NULL, .n_cut_points = x->n_cuts,
                          .station_stride = x->fixed_angles ? 0u : 4u, .ctx = x };
}
