/* steeropt_axles.c - `steeropt axles`: the axle positions (and, unless fixed, the
 * 8 maximum angles) optimised for the 10 km/h steady turn (J of eq. 4.10), the
 * optimised and the reference layout then searched in the NATO double lane
 * change for their clearance, and each axle moved alone across its allowed range
 * around the optimum: radius, slip, J and lane-change clearance per point, the
 * finite-difference slopes, axles.csv and axles.svg (docs/optimiser.md, "Axle
 * positions"). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_cfgfile.h"
#include "ms_dlc.h"
#include "ms_dlc_search.h"
#include "ms_lane_estimate.h"
#include "ms_prob_axles.h"
#include "ms_prob_dlc.h"
#include "ms_steercfg.h"
#include "ms_svg.h"
#include "ms_textfile.h"
#include "ms_vehfile.h"
#include "steeropt.h"

#define AX_MAX_SENS 41u
#define AX_DEFAULT_SENS 5u
#define AX_DEFAULT_BUDGET 1000u
#define AX_DEFAULT_MARGIN_MM 1000.0
#define AX_DEFAULT_FD_MM 10.0

/* One layout's figures: the turn, J, the lane change with a given function. */
typedef struct {
    double pos[MS_AXLES_N];
    int turn_ok;
    ms_turn_result turn;
    double j;
    int dlc_ok;
    ms_dlc_result dlc;
} layout_fig;

/* A layout's own lane-change search. */
typedef struct {
    int ok;
    int seeded;                 /* the first population around the model estimate */
    ms_lane_estimate est;       /* that estimate (the linear model's gains of this layout) */
    ms_dlc_search_result r;
    ms_lane_params lp;
} layout_search;

typedef struct {
    common_opts c;
    ms_prob_axles x;
    double b1;
    ms_axles_bounds bo;
    int angles_fixed;
    int32_t fixed_mdeg[MS_TURN_GENES];
    uint64_t dlc_budget;
    double margin_mm;
    unsigned sens_points;
    double fd_step_mm;
    unsigned threads;
    char bounds_from[160];      /* where each bound came from */
    int dlc_constraint;         /* --dlc-constraint: pass with the reference's function */
    ms_lane_params lp_c;        /* that function */
    layout_fig opt_c;           /* the optimum driven by it */
    /* results */
    int32_t opt_mdeg[MS_TURN_GENES], ref_mdeg[MS_TURN_GENES];
    double ref_pos[MS_AXLES_N];
    layout_fig opt, ref;
    layout_search s_opt, s_ref;
    layout_fig sens[MS_AXLES_N][AX_MAX_SENS];
    layout_fig sens_c[MS_AXLES_N][AX_MAX_SENS];   /* --dlc-constraint: the points with its function */
    double sens_lo[MS_AXLES_N], sens_hi[MS_AXLES_N];
    layout_fig fd[MS_AXLES_N][2];
} axles_run;

static axles_run g_ax;   /* large (the sensitivity figures): one per process */

static void dlc_opts(ms_dlc_opts *o)
{
    ms_dlc_opts_default(o);
}

/* The figures of one layout: the turn (J) and, with lp, the lane change driven by lp. */
static void eval_layout(const axles_run *s, const double *pos, const int32_t *mdeg, const ms_lane_params *lp,
                        layout_fig *f)
{
    ms_vehicle_params vp;
    memmove(f->pos, pos, sizeof f->pos); /* pos may be f->pos */
    ms_prob_axles_vehicle(&s->x, pos, &vp);
    f->turn_ok = ms_turn_run_local(&vp, &s->x.t.opts, mdeg, NULL, &f->turn) == MS_TURN_OK && !f->turn.lost;
    f->j = f->turn_ok ? ms_prob_turn_biased(s->b1, f->turn.radius_mm, f->turn.max_slip_deg) : NAN;
    f->dlc_ok = 0;
    if (lp) {
        ms_dlc_opts o;
        dlc_opts(&o);
        f->dlc_ok = ms_dlc_run_local(&vp, &o, lp, mdeg, NULL, &f->dlc) == MS_DLC_OK;
    }
}

/* The lane-change search of one layout (seeded from the model estimate where it works). */
static int search_layout(const axles_run *s, const double *pos, const int32_t *mdeg, layout_search *ls)
{
    ms_vehicle_params vp;
    ms_prob_axles_vehicle(&s->x, pos, &vp);
    ms_dlc_opts o;
    dlc_opts(&o);
    o.stop_after_course = true; /* the cost is complete once every corner has left the course */
    double lo, hi;
    ms_prob_dlc_b1_range(&o, &lo, &hi);
    ms_prob_dlc d;
    memset(ls, 0, sizeof *ls);
    if (!ms_prob_dlc_init_ex(&d, &vp, &o, mdeg, MS_LANE_B1_FIXED_S, true, lo, hi, NULL))
        return -1;
    d.margin_mm = s->margin_mm;
    const char *why = NULL;
    if (ms_lane_estimate_run(&vp, mdeg, &o, true, &ls->est, &why) == 0 && ms_prob_dlc_seed(&d, &ls->est.lp))
        ls->seeded = 1;
    ms_ga_settings set;
    ms_dlc_search_settings(&set, s->c.set.seed);
    if (ms_dlc_search(&d, &set, (uint32_t)s->dlc_budget, &ls->r))
        return -1;
    if (d.margin_mm > 0.0) {
        /* --dlc-margin only steers the refinement toward clearance; the search's verdict asks for
         * that margin, this study's is a clean pass of the genes as saved (margin 0) */
        ms_prob_dlc d0 = d;
        d0.margin_mm = 0.0;
        ms_dlc_replay rep;
        ls->r.passed = ms_prob_dlc_replay(&d0, ls->r.genes,
                                          ls->r.refined ? MS_DLC_POLISH_DECIMALS : MS_DLC_GRID_DECIMALS, NULL, &rep);
    }
    ms_prob_dlc_params(&d, ls->r.genes, &ls->lp);
    ls->ok = 1;
    return 0;
}

/* The sensitivity points of axle k: N evenly over its range, the one nearest the optimum moved onto it. */
static double sens_x(const axles_run *s, unsigned k, unsigned i)
{
    const unsigned n = s->sens_points;
    const double lo = s->sens_lo[k], hi = s->sens_hi[k], x0 = s->opt.pos[k];
    unsigned near = 0;
    double best = INFINITY;
    for (unsigned j = 0; j < n; j++) {
        const double xj = lo + (hi - lo) * j / (n - 1);
        if (fabs(xj - x0) < best) {
            best = fabs(xj - x0);
            near = j;
        }
    }
    if (i == near)
        return x0;
    return round((lo + (hi - lo) * i / (n - 1)) / MS_AXLES_GRID_M) * MS_AXLES_GRID_M; /* the genes' grid */
}

/* The finite-difference points of axle k: x0 - h and x0 + h, each clamped to the axle's range (a
 * one-sided or shorter difference at a bound; no slope only when the range is a single point). */
static double fd_x(const axles_run *s, unsigned k, unsigned side)
{
    const double h = s->fd_step_mm / 1000.0, x0 = s->opt.pos[k];
    return side ? fmin(x0 + h, s->sens_hi[k]) : fmax(x0 - h, s->sens_lo[k]);
}

/* Work items: 0, 1 = the two searches; then the sensitivity and the finite-difference points. */
static int item_search(void *ctx, uint32_t i)
{
    axles_run *s = ctx;
    if (stop_requested())
        return 0;
    if (i == 1 && s->s_ref.ok)
        return 0; /* searched before the run (--dlc-constraint) */
    return i == 0 ? search_layout(s, s->opt.pos, s->opt_mdeg, &s->s_opt)
                  : search_layout(s, s->ref_pos, s->ref_mdeg, &s->s_ref);
}

static int item_point(void *ctx, uint32_t i)
{
    axles_run *s = ctx;
    if (stop_requested())
        return 0;
    const unsigned n_sens = MS_AXLES_N * s->sens_points;
    const ms_lane_params *lp = s->s_opt.ok ? &s->s_opt.lp : NULL;
    double pos[MS_AXLES_N];
    memcpy(pos, s->opt.pos, sizeof pos);
    if (i < n_sens) {
        const unsigned k = i / s->sens_points, j = i % s->sens_points;
        pos[k] = sens_x(s, k, j);
        eval_layout(s, pos, s->opt_mdeg, lp, &s->sens[k][j]);
        if (s->dlc_constraint)
            eval_layout(s, pos, s->opt_mdeg, &s->lp_c, &s->sens_c[k][j]);
    } else {
        const unsigned q = i - n_sens, k = q / 2u, side = q % 2u;
        pos[k] = fd_x(s, k, side);
        eval_layout(s, pos, s->opt_mdeg, lp, &s->fd[k][side]);
    }
    return 0;
}

static double clearance_of(const layout_fig *f)
{
    return f->dlc_ok && f->dlc.cost.have_clearance ? f->dlc.cost.min_clearance_mm : NAN;
}

static double search_clearance(const layout_search *ls, const layout_fig *f)
{
    return ls->ok ? clearance_of(f) : NAN;
}

/* d(value)/dx at the optimum per metre (central where both sides are inside the range). */
static double slope(const axles_run *s, unsigned k, double (*val)(const layout_fig *))
{
    const layout_fig *a = &s->fd[k][0], *b = &s->fd[k][1];
    const double xa = a->pos[k], xb = b->pos[k];
    if (!(xb - xa >= 0.5 * MS_AXLES_GRID_M)) /* no room to move */
        return NAN;
    return (val(b) - val(a)) / (xb - xa);
}

/* One-sided: x0 - h to x0 (side 0) or x0 to x0 + h (side 1).  The maximum slip and the clearance
 * are a maximum / minimum over tires and corners: at an optimum they often have a kink, where the
 * central difference is the mean of two different one-sided slopes. */
static double slope_side(const axles_run *s, unsigned k, unsigned side, double (*val)(const layout_fig *))
{
    const layout_fig *f = &s->fd[k][side];
    const double d = f->pos[k] - s->opt.pos[k];
    if (fabs(d) < 0.5 * MS_AXLES_GRID_M) /* the optimum at that end of its range */
        return NAN;
    return (val(f) - val(&s->opt)) / d;
}

static double v_radius(const layout_fig *f) { return f->turn_ok ? f->turn.radius_mm : NAN; }
static double v_slip(const layout_fig *f) { return f->turn_ok ? f->turn.max_slip_deg : NAN; }
static double v_j(const layout_fig *f) { return f->j; }

static void print_layout(const char *prefix, const layout_fig *f, const layout_search *ls)
{
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        printf("%sx%u_m=%.4f\n", prefix, k + 1u, f->pos[k]);
    for (unsigned k = 0; k + 1 < MS_AXLES_N; k++)
        printf("%sspacing%u%u_m=%.4f\n", prefix, k + 1u, k + 2u, f->pos[k] - f->pos[k + 1]);
    printf("%sturn_ok=%d\n", prefix, f->turn_ok);
    printf("%sradius_mm=%.3f\n%smax_slip_deg=%.4f\n%sJ=%.6f\n", prefix, v_radius(f), prefix, v_slip(f), prefix, f->j);
    printf("%slat_acc_body_g=%.4f\n%sroll_deg=%.4f\n%smin_fz_n=%.1f\n%sturn_steady=%d\n", prefix,
           f->turn.lat_acc_body_g, prefix, f->turn.roll_deg, prefix, f->turn.min_fz_n, prefix,
           f->turn_ok && f->turn.steady);
    if (!ls)
        return;
    printf("%sdlc_searched=%d\n", prefix, ls->ok);
    if (!ls->ok)
        return;
    double a[MS_LANE_N_PARAMS];
    ms_lane_params_to_array(&ls->lp, a);
    if (ls->seeded)
        printf("%sest_lat_acc_gain_mps2_per_deg=%.4f\n%sest_yaw_rate_gain_dps_per_deg=%.4f\n"
               "%sest_understeer_rad_per_mps2=%.6f\n%sest_delay_s=%.4f\n",
               prefix, ls->est.lat_acc_gain, prefix, ls->est.yaw_rate_gain, prefix, ls->est.understeer_rad_per_mps2,
               prefix, ls->est.delay_s);
    printf("%sdlc_seeded_from_model=%d\n%sdlc_evaluations=%u\n%sdlc_refined=%d\n", prefix, ls->seeded, prefix,
           ls->r.evaluations, prefix, ls->r.refined ? 1 : 0);
    printf("%sdlc_params=%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", prefix, a[0], a[1], a[2], a[3], a[4], a[5], a[6],
           a[7]);
    printf("%sdlc_status=%s\n", prefix, f->dlc_ok ? "ok" : ms_dlc_status_name(f->dlc.status));
    if (!f->dlc_ok && f->dlc.status == MS_DLC_E_MODEL)
        printf("%sdlc_model_error=%s (%s) at %.2f s\n", prefix, ms_vehicle_status_name(f->dlc.model_err.code),
               f->dlc.model_err.field ? f->dlc.model_err.field : "-", f->dlc.simulated_s);
    printf("%sdlc_passed=%d\n%sdlc_cost_mm=%.3f\n%smin_clearance_mm=%.1f\n%slift_off=%d\n%smax_lat_acc_g=%.4f\n",
           prefix, f->dlc_ok && f->dlc.passed, prefix, f->dlc.cost_mm, prefix, search_clearance(ls, f), prefix,
           f->dlc.lift_off, prefix, f->dlc.max_lat_acc_g);
}

/* axles.csv (temp + rename): one row per sensitivity point. */
static int write_csv(const axles_run *s, const char *path)
{
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) != 0)
        return 1;
    fprintf(af.f, "axle,dx_m,x_m,radius_mm,max_slip_deg,J,turn_steady,dlc_passed,min_clearance_mm,lift_off\n");
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        for (unsigned j = 0; j < s->sens_points; j++) {
            const layout_fig *f = &s->sens[k][j];
            fprintf(af.f, "%u,%.4f,%.4f,%.3f,%.4f,%.6f,%d,%d,%.1f,%d\n", k + 1u, f->pos[k] - s->opt.pos[k], f->pos[k],
                    v_radius(f), v_slip(f), f->j, f->turn_ok && f->turn.steady, f->dlc_ok && f->dlc.passed,
                    clearance_of(f), f->dlc_ok && f->dlc.lift_off);
        }
    return ms_atomic_commit(&af) ? 1 : 0;
}

static const char *const axle_colors[MS_AXLES_N] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};

/* One panel of the sensitivities: value against displacement, a line per axle, the optimum marked. */
static void sens_panel(ms_svg *g, const axles_run *s, double py, double (*val)(const layout_fig *),
                       const char *title, const char *ylabel)
{
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    double dx[AX_MAX_SENS], v[AX_MAX_SENS];
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        for (unsigned j = 0; j < s->sens_points; j++) {
            dx[0] = s->sens[k][j].pos[k] - s->opt.pos[k];
            v[0] = val(&s->sens[k][j]);
            ms_svg_extend_range(&xlo, &xhi, dx, 1, 1);
            ms_svg_extend_range(&ylo, &yhi, v, 1, 1);
        }
    ms_svg_nice_range(&xlo, &xhi);
    ms_svg_nice_range(&ylo, &yhi);
    ms_svg_panel(g, 80, py, 620, 200, xlo, xhi, ylo, yhi, title, "axle displacement from the optimum (m)", ylabel);
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        for (unsigned j = 0; j < s->sens_points; j++) {
            dx[j] = s->sens[k][j].pos[k] - s->opt.pos[k];
            v[j] = val(&s->sens[k][j]);
        }
        char label[16];
        snprintf(label, sizeof label, "axle %u", k + 1u);
        ms_svg_line(g, dx, 1, v, 1, s->sens_points, axle_colors[k], 1.8, NULL, label);
        ms_svg_markers(g, dx, 1, v, 1, s->sens_points, axle_colors[k], 'o', 3.0, NULL);
    }
    const double zero = 0.0, vo = val(&s->opt);
    ms_svg_markers(g, &zero, 1, &vo, 1, 1, "#000000", 'x', 7.0, "optimum");
    ms_svg_legend(g, 0);
}

/* The hull outline and the wheels of a layout (top view), in the current panel. */
static void draw_layout(ms_svg *g, const ms_vehicle_params *vp, const double *pos, const char *color,
                        const char *dash, const char *label)
{
    const double r = (double)vp->tire.unloaded_radius_m, w = (double)vp->tire.width_m;
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        for (int side = -1; side <= 1; side += 2) {
            const double yc = side * (double)vp->axle[k].track_m / 2.0;
            const double px[5] = {pos[k] - r, pos[k] + r, pos[k] + r, pos[k] - r, pos[k] - r};
            const double py[5] = {yc - w / 2, yc - w / 2, yc + w / 2, yc + w / 2, yc - w / 2};
            ms_svg_line(g, px, 1, py, 1, 5, color, 1.5, dash, k == 0 && side == -1 ? label : NULL);
        }
}

static int write_svg(const axles_run *s, const char *path)
{
    ms_svg g;
    if (!ms_svg_open(&g, path, 760, 1180, "steeropt axles: each axle moved alone around the optimised layout"))
        return 1;
    sens_panel(&g, s, 60, v_radius, "curb-to-curb turning radius, 10 km/h", "radius (mm)");
    sens_panel(&g, s, 330, v_slip, "maximum tire slip, 10 km/h", "max slip (deg)");
    sens_panel(&g, s, 600, clearance_of, "lane-change clearance, 80 km/h (the optimum's tuned function)",
               "min clearance (mm)");
    /* the layout drawing: hull outline, reference and optimised wheels, to scale */
    const ms_vehicle_params *vp = s->c.vehicle;
    const double fr = (double)vp->body_front_m, re = (double)vp->body_rear_m, hw = (double)vp->body_width_m / 2.0;
    const double xspan = fr + re + 1.0, yspan = xspan * 200.0 / 620.0;
    ms_svg_panel(&g, 80, 870, 620, 200, -re - 0.5, fr + 0.5, -yspan / 2.0, yspan / 2.0,
                 "layout (top view, to scale): hull, reference and optimised axles", "x from the CoG (m)", "y (m)");
    const double hx[5] = {-re, fr, fr, -re, -re}, hy[5] = {-hw, -hw, hw, hw, -hw};
    ms_svg_line(&g, hx, 1, hy, 1, 5, "#555555", 1.2, NULL, "hull");
    draw_layout(&g, vp, s->ref_pos, "#888888", "5,3", "reference");
    draw_layout(&g, vp, s->opt.pos, "#d62728", NULL, "optimised");
    const double zx = 0.0, zy = 0.0;
    ms_svg_markers(&g, &zx, 1, &zy, 1, 1, "#000000", 'x', 7.0, "CoG");
    ms_svg_legend(&g, 0);
    return ms_svg_close(&g) ? 0 : 1;
}

/* The reference design: the vehicle's own layout with the held angles, or the original configuration's. */
static void set_reference(axles_run *s)
{
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        s->ref_pos[k] = (double)s->c.vehicle->axle[k].x_m;
    memcpy(s->ref_mdeg, s->angles_fixed ? s->fixed_mdeg : ms_maxangles_original.thesis_mdeg, sizeof s->ref_mdeg);
}

static void print_params(const char *key, const ms_lane_params *lp)
{
    double a[MS_LANE_N_PARAMS];
    ms_lane_params_to_array(lp, a);
    printf("%s=%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", key, a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]);
}

static int axles_report(app *a, const ms_ga *ga, const char *dir)
{
    axles_run *s = a->ctx;
    const double *best = ms_ga_genes(ga, 0);
    ms_prob_axles_positions(&s->x, best, s->opt.pos);
    ms_prob_axles_mdeg(&s->x, best, s->opt_mdeg);
    set_reference(s);
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        ms_prob_axles_range(&s->x, s->opt.pos, k, &s->sens_lo[k], &s->sens_hi[k]);
    ms_ga_pool pool;
    if (ms_ga_pool_start(&pool, s->threads)) {
        fprintf(stderr, "steeropt: cannot start %u threads\n", s->threads);
        return -1;
    }
    int rc = 0;
    if (s->dlc_budget) {
        if (!s->c.quiet)
            fprintf(stderr, "lane-change searches of the optimised and the reference layout (at most %" PRIu64
                            " lane changes each)\n", s->dlc_budget);
        rc = ms_ga_pool_for(&pool, 2, item_search, s);
    }
    /* the optimum's and the reference's own figures, each with its own tuned function */
    eval_layout(s, s->opt.pos, s->opt_mdeg, s->s_opt.ok ? &s->s_opt.lp : NULL, &s->opt);
    eval_layout(s, s->ref_pos, s->ref_mdeg, s->s_ref.ok ? &s->s_ref.lp : NULL, &s->ref);
    const uint32_t n_items = MS_AXLES_N * s->sens_points + 2u * MS_AXLES_N;
    if (!rc) {
        if (!s->c.quiet)
            fprintf(stderr, "sensitivities: %u layouts (turn%s each)\n", n_items,
                    s->s_opt.ok ? " and lane change" : "");
        rc = ms_ga_pool_for(&pool, n_items, item_point, s);
    }
    ms_ga_pool_stop(&pool);
    if (rc || stop_requested()) {
        fprintf(stderr, "steeropt: %s\n", rc ? "a lane-change search failed" : "interrupted");
        return -1;
    }
    const int32_t *m = s->opt_mdeg;
    printf("angles_deg=%g,%g,%g,%g,%g,%g,%g,%g\n", m[0] / 1000.0, m[1] / 1000.0, m[2] / 1000.0, m[3] / 1000.0,
           m[4] / 1000.0, m[5] / 1000.0, m[6] / 1000.0, m[7] / 1000.0);
    m = s->ref_mdeg;
    printf("ref_angles_deg=%g,%g,%g,%g,%g,%g,%g,%g\n", m[0] / 1000.0, m[1] / 1000.0, m[2] / 1000.0, m[3] / 1000.0,
           m[4] / 1000.0, m[5] / 1000.0, m[6] / 1000.0, m[7] / 1000.0);
    printf("bound_front_m=%.3f\nbound_rear_m=%.3f\nmin_spacing_m=%.3f\n", (double)s->x.front_mm / 1000.0,
           (double)s->x.rear_mm / 1000.0, (double)s->x.spacing_mm / 1000.0);
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        printf("x%u_bounds_m=%.3f,%.3f\n", k + 1u, s->x.lo[s->x.pos0 + k], s->x.hi[s->x.pos0 + k]);
    int ref_inside = 1;
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        double lo, hi;
        ms_prob_axles_range(&s->x, s->ref_pos, k, &lo, &hi);
        ref_inside &= s->ref_pos[k] >= lo - 1e-9 && s->ref_pos[k] <= hi + 1e-9;
    }
    printf("ref_inside_bounds=%d\n", ref_inside);
    print_layout("opt_", &s->opt, s->dlc_budget ? &s->s_opt : NULL);
    print_layout("ref_", &s->ref, s->dlc_budget ? &s->s_ref : NULL);
    if (s->dlc_constraint) {
        print_params("constraint_dlc_params", &s->lp_c);
        eval_layout(s, s->opt.pos, s->opt_mdeg, &s->lp_c, &s->opt_c);
        printf("opt_constraint_dlc_status=%s\nopt_constraint_dlc_passed=%d\nopt_constraint_min_clearance_mm=%.1f\n",
               s->opt_c.dlc_ok ? "ok" : ms_dlc_status_name(s->opt_c.dlc.status), s->opt_c.dlc_ok && s->opt_c.dlc.passed,
               clearance_of(&s->opt_c));
    }
    printf("change_radius_mm=%.3f\nchange_max_slip_deg=%.4f\nchange_J=%.6f\n", v_radius(&s->opt) - v_radius(&s->ref),
           v_slip(&s->opt) - v_slip(&s->ref), s->opt.j - s->ref.j);
    if (s->dlc_budget)
        printf("change_min_clearance_mm=%.1f\n", search_clearance(&s->s_opt, &s->opt) - search_clearance(&s->s_ref, &s->ref));
    printf("sens_lane_function=%s\n", s->s_opt.ok ? "the optimum's tuned function, held" : "none (--dlc-budget 0)");
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        printf("x%u_range_m=%.3f,%.3f\nx%u_range_width_mm=%.0f\n", k + 1u, s->sens_lo[k], s->sens_hi[k], k + 1u,
               (s->sens_hi[k] - s->sens_lo[k]) * 1000.0);
        for (unsigned j = 0; j < s->sens_points; j++) {
            const layout_fig *f = &s->sens[k][j];
            printf("x%u_p%u=dx_m %.4f x_m %.4f radius_mm %.3f max_slip_deg %.4f J %.6f min_clearance_mm %.1f "
                   "dlc_passed %d lift_off %d\n",
                   k + 1u, j + 1u, f->pos[k] - s->opt.pos[k], f->pos[k], v_radius(f), v_slip(f), f->j,
                   clearance_of(f), f->dlc_ok && f->dlc.passed, f->dlc_ok && f->dlc.lift_off);
            if (s->dlc_constraint) {
                const layout_fig *fc = &s->sens_c[k][j];
                printf("x%u_p%u_constraint=dlc_passed %d dlc_cost_mm %.3f min_clearance_mm %.1f\n", k + 1u, j + 1u,
                       fc->dlc_ok && fc->dlc.passed, fc->dlc_ok ? fc->dlc.cost_mm : NAN, clearance_of(fc));
            }
        }
        printf("x%u_dradius_dx_mm_per_m=%.3f\nx%u_dslip_dx_deg_per_m=%.5f\nx%u_dJ_dx_per_m=%.6f\n", k + 1u,
               slope(s, k, v_radius), k + 1u, slope(s, k, v_slip), k + 1u, slope(s, k, v_j));
        printf("x%u_dclearance_dx_mm_per_m=%.2f\n", k + 1u, slope(s, k, clearance_of));
        static const char *const side_name[2] = {"back", "fwd"};
        for (unsigned sd = 0; sd < 2; sd++)
            printf("x%u_dradius_dx_%s_mm_per_m=%.3f\nx%u_dslip_dx_%s_deg_per_m=%.5f\nx%u_dJ_dx_%s_per_m=%.6f\n"
                   "x%u_dclearance_dx_%s_mm_per_m=%.2f\n",
                   k + 1u, side_name[sd], slope_side(s, k, sd, v_radius), k + 1u, side_name[sd],
                   slope_side(s, k, sd, v_slip), k + 1u, side_name[sd], slope_side(s, k, sd, v_j), k + 1u,
                   side_name[sd], slope_side(s, k, sd, clearance_of));
    }
    char path[PATH_CAP];
    if (path_in(path, sizeof path, dir, "axles.csv"))
        return -1;
    if (write_csv(s, path)) {
        fprintf(stderr, "steeropt: %s: %s\n", path, ms_atomic_strerror(errno));
        rc = -1;
    }
    printf("axles_csv=%s\n", path);
    if (path_in(path, sizeof path, dir, "axles.svg"))
        return -1;
    if (write_svg(s, path)) {
        fprintf(stderr, "steeropt: %s: %s\n", path, ms_atomic_strerror(errno));
        rc = -1;
    }
    printf("axles_svg=%s\n", path);
    /* human tables */
    printf("\n%-24s %12s %12s %10s\n", "", "reference", "optimised", "change");
    for (unsigned k = 0; k < MS_AXLES_N; k++) {
        char name[32];
        snprintf(name, sizeof name, "axle %u x (m)", k + 1u);
        printf("%-24s %12.4f %12.4f %10.4f\n", name, s->ref.pos[k], s->opt.pos[k], s->opt.pos[k] - s->ref.pos[k]);
    }
    printf("%-24s %12.2f %12.2f %10.2f\n", "radius (mm)", v_radius(&s->ref), v_radius(&s->opt),
           v_radius(&s->opt) - v_radius(&s->ref));
    printf("%-24s %12.3f %12.3f %10.3f\n", "max slip (deg)", v_slip(&s->ref), v_slip(&s->opt),
           v_slip(&s->opt) - v_slip(&s->ref));
    printf("%-24s %12.4f %12.4f %10.4f\n", "J (eq. 4.10)", s->ref.j, s->opt.j, s->opt.j - s->ref.j);
    if (s->dlc_budget) {
        printf("%-24s %12.1f %12.1f %10.1f\n", "lane-change clear. (mm)", search_clearance(&s->s_ref, &s->ref),
               search_clearance(&s->s_opt, &s->opt),
               search_clearance(&s->s_opt, &s->opt) - search_clearance(&s->s_ref, &s->ref));
        printf("%-24s %12s %12s\n", "lane change", s->ref.dlc_ok && s->ref.dlc.passed ? "pass" : "fail",
               s->opt.dlc_ok && s->opt.dlc.passed ? "pass" : "fail");
    }
    printf("\ncentral differences at the optimum (one-sided: the _back / _fwd keys)\n");
    printf("%-5s %14s %16s %14s %20s\n", "axle", "radius mm/m", "slip deg/m", "J 1/m", "clearance mm/m");
    for (unsigned k = 0; k < MS_AXLES_N; k++)
        printf("%-5u %14.2f %16.4f %14.5f %20.1f\n", k + 1u, slope(s, k, v_radius), slope(s, k, v_slip),
               slope(s, k, v_j), slope(s, k, clearance_of));
    printf("plots: %s/axles.svg %s/fitness.svg; table: %s/axles.csv\n", dir, dir, dir);
    return rc;
}

static const char axles_help[] =
    "usage: steeropt axles [--angles L1,..,R4 | --config original|FILE] [options]\n"
    "Optimise the longitudinal positions of the 4 axles (and the 8 maximum angles, unless fixed)\n"
    "for the 10 km/h steady turn (J of eq. 4.10 with --bias), inside the hull's bounds; then search\n"
    "the NATO double lane change at 80 km/h of the optimised and of the reference layout for their\n"
    "clearance, and move each axle alone across its allowed range around the optimum (radius, slip,\n"
    "J, clearance with the optimum's lane-change function; finite-difference slopes).\n"
    "  --angles L1,..,R4    hold these maximum angles (deg, thesis signs); default: optimised\n"
    "  --config original|FILE  hold the angles of METHOD.md 1.1 or of a steeropt best.cfg\n"
    "  --bias B1            radius bias b1 of eq. 4.10, 0..1 (default 0.5)\n"
    "  --overhang-front M   hull front ahead of axle 1's tire, 0..10 m\n"
    "  --overhang-rear M    hull rear behind axle 4's tire, 0..10 m\n"
    "  --wheel-gap M        gap between the tires of adjacent axles, 0..10 m (minimum spacing =\n"
    "                       tire diameter + gap); each of the three: the option, else the vehicle\n"
    "                       file's [layout] key of that name (_m), else 0.5, 0.5, 0.2 m\n"
    "  --dlc-budget N       lane changes per layout search (default 1000, 0 = no lane change, >= 200)\n"
    "  --dlc-margin MM      the search's refinement seeks this clearance (default 1000: the most it\n"
    "                       finds within the budget)\n"
    "  --sens-points N      points per axle across its range, 2..41 (default 5, with the optimum)\n"
    "  --dlc-constraint     a layout must also pass the lane change driven by the function tuned on\n"
    "                       the reference layout (one lane change per evaluation; infeasible otherwise)\n"
    "  --fd-step MM         finite-difference step of the slopes, 1..500 mm (default 10)\n"
    "No J target by default (--best-target / --avg-target set one): the run ends at --max-gen or the stall.\n"
    "Files in --out DIR (default build/steeropt-axles): axles.csv, axles.svg and the harness's files.\n";

static int resume_settings(axles_run *s, const ms_ckpt_header *h)
{
    char err[400] = "";
    uint64_t u = 0, sp = 0;
    int bad = ms_ckpt_extra_number(h, "bias", 0.0, 1.0, &s->b1, err, sizeof err);
    if (!bad)
        bad = ms_ckpt_extra_number(h, "overhang_front_m", 0.0, 10.0, &s->bo.overhang_front_m, err, sizeof err);
    if (!bad)
        bad = ms_ckpt_extra_number(h, "overhang_rear_m", 0.0, 10.0, &s->bo.overhang_rear_m, err, sizeof err);
    if (!bad)
        bad = ms_ckpt_extra_number(h, "wheel_gap_m", 0.0, 10.0, &s->bo.wheel_gap_m, err, sizeof err);
    if (!bad)
        bad = ms_ckpt_extra_number(h, "dlc_margin_mm", 0.0, 100000.0, &s->margin_mm, err, sizeof err);
    if (!bad)
        bad = ms_ckpt_extra_number(h, "fd_step_mm", 1.0, 500.0, &s->fd_step_mm, err, sizeof err);
    if (!bad)
        bad = ms_ckpt_extra_uint(h, "dlc_budget", 0, 10000000u, &u, err, sizeof err);
    if (!bad)
        bad = ms_ckpt_extra_uint(h, "sens_points", 2, AX_MAX_SENS, &sp, err, sizeof err);
    if (bad == 1)
        snprintf(err, sizeof err, "the checkpoint lacks an extra of the axles study");
    const char *ang = ms_ckpt_extra(h, "angles");
    if (!bad && !ang) {
        bad = 1;
        snprintf(err, sizeof err, "the checkpoint lacks extra angles");
    }
    if (!bad && strcmp(ang, "optimised")) {
        char e2[300];
        if (ms_steercfg_parse_mdeg(ang, 4, s->fixed_mdeg, e2, sizeof e2) != 0) {
            bad = -1;
            snprintf(err, sizeof err, "checkpoint extra angles: %s", e2);
        }
        s->angles_fixed = 1;
    }
    const char *bf = ms_ckpt_extra(h, "bounds_from");
    if (!bad && (!bf || strlen(bf) >= sizeof s->bounds_from)) {
        bad = 1;
        snprintf(err, sizeof err, "the checkpoint lacks extra bounds_from (or it is longer than %zu bytes)",
                 sizeof s->bounds_from - 1);
    }
    if (bad) {
        fprintf(stderr, "steeropt: --resume %s: %s\n", s->c.resume_dir, err);
        return 1;
    }
    snprintf(s->bounds_from, sizeof s->bounds_from, "%s", bf);
    uint64_t dc = 0;
    if (ms_ckpt_extra_uint(h, "dlc_constraint", 0, 1, &dc, err, sizeof err)) {
        fprintf(stderr, "steeropt: --resume %s: %s\n", s->c.resume_dir, err[0] ? err : "no extra dlc_constraint");
        return 1;
    }
    s->dlc_constraint = (int)dc;
    if (dc) {
        const char *cp = ms_ckpt_extra(h, "dlc_constraint_params");
        double v[MS_LANE_N_PARAMS + 1];
        ms_lane_check why;
        if (!cp || ms_text_numbers(cp, v, MS_LANE_N_PARAMS + 1) != MS_LANE_N_PARAMS) {
            fprintf(stderr, "steeropt: --resume %s: checkpoint extra dlc_constraint_params = '%s' (allowed: 8 numbers)\n",
                    s->c.resume_dir, cp ? cp : "(missing)");
            return 1;
        }
        ms_lane_params_from_array(&s->lp_c, v);
        if (!ms_lane_params_validate(&s->lp_c, false, &why)) {
            fprintf(stderr, "steeropt: --resume %s: checkpoint extra dlc_constraint_params: %s: %s\n", s->c.resume_dir,
                    ms_lane_param_name(why.param), why.rule);
            return 1;
        }
    }
    s->dlc_budget = u;
    s->sens_points = (unsigned)sp;
    return 0;
}

int cmd_axles(int argc, char **argv)
{
    axles_run *s = &g_ax;
    memset(s, 0, sizeof *s);
    common_defaults(&s->c);
    /* no J target: a layout study runs to its generation limit or the stall (J = 0 is the thesis's
     * "7000 mm and 3 deg" mark, not an end for a design search); --best-target / --avg-target set them */
    s->c.set.use_best_target = false;
    s->c.set.use_avg_target = false;
    s->b1 = 0.5;
    s->bo = (ms_axles_bounds){MS_AXLES_DEFAULT_OVERHANG_M, MS_AXLES_DEFAULT_OVERHANG_M, MS_AXLES_DEFAULT_WHEEL_GAP_M};
    s->dlc_budget = AX_DEFAULT_BUDGET;
    s->margin_mm = AX_DEFAULT_MARGIN_MM;
    s->sens_points = AX_DEFAULT_SENS;
    s->fd_step_mm = AX_DEFAULT_FD_MM;
    int angles_given = 0, config_given = 0, of_given = 0, or_given = 0, gap_given = 0;
    const ms_opt opts[] = {
        {.name = "--angles", .kind = MS_OPT_CUSTOM, .dst = s->fixed_mdeg, .parse = so_opt_angles, .flags = SO_PROBLEM,
         .given = &angles_given},
        {.name = "--config", .kind = MS_OPT_CUSTOM, .dst = s->fixed_mdeg, .parse = so_opt_config, .flags = SO_PROBLEM,
         .given = &config_given},
        {.name = "--bias", .kind = MS_OPT_DOUBLE, .dst = &s->b1, .lo = 0.0, .hi = 1.0, .flags = SO_PROBLEM},
        {.name = "--overhang-front", .kind = MS_OPT_DOUBLE, .dst = &s->bo.overhang_front_m, .lo = 0.0, .hi = 10.0,
         .allowed = "0 .. 10 m", .flags = SO_PROBLEM, .given = &of_given},
        {.name = "--overhang-rear", .kind = MS_OPT_DOUBLE, .dst = &s->bo.overhang_rear_m, .lo = 0.0, .hi = 10.0,
         .allowed = "0 .. 10 m", .flags = SO_PROBLEM, .given = &or_given},
        {.name = "--wheel-gap", .kind = MS_OPT_DOUBLE, .dst = &s->bo.wheel_gap_m, .lo = 0.0, .hi = 10.0,
         .allowed = "0 .. 10 m", .flags = SO_PROBLEM, .given = &gap_given},
        {.name = "--dlc-budget", .kind = MS_OPT_U64, .dst = &s->dlc_budget, .ulo = 0, .uhi = 10000000,
         .flags = SO_PROBLEM},
        {.name = "--dlc-margin", .kind = MS_OPT_DOUBLE, .dst = &s->margin_mm, .lo = 0.0, .hi = 100000.0,
         .allowed = "0 .. 100000 mm", .flags = SO_PROBLEM},
        {.name = "--sens-points", .kind = MS_OPT_UINT, .dst = &s->sens_points, .ulo = 2, .uhi = AX_MAX_SENS,
         .flags = SO_PROBLEM},
        {.name = "--dlc-constraint", .kind = MS_OPT_FLAG, .dst = &s->dlc_constraint, .flags = SO_PROBLEM},
        {.name = "--fd-step", .kind = MS_OPT_DOUBLE, .dst = &s->fd_step_mm, .lo = 1.0, .hi = 500.0,
         .allowed = "1 .. 500 mm", .flags = SO_PROBLEM},
    };
    ms_ckpt_header h;
    const int r = parse_cmdline(argc, argv, "axles", axles_help, opts, ARRAY_LEN(opts), &s->c, &h);
    if (r)
        return r == PARSED_HELP ? 0 : r;
    if (angles_given && config_given) {
        fprintf(stderr, "steeropt axles: --angles and --config cannot both be given (allowed: one of them)\n");
        return USAGE_ERR;
    }
    s->angles_fixed = angles_given || config_given;
    if (s->c.resume_dir && resume_settings(s, &h))
        return 1;
    if (s->dlc_budget && s->dlc_budget < MS_DLC_SEARCH_MIN_BUDGET) {
        fprintf(stderr, "steeropt axles: --dlc-budget %" PRIu64 " is not allowed (allowed: 0 = no lane change, or "
                        "%u .. 10000000 lane changes)\n", s->dlc_budget, MS_DLC_SEARCH_MIN_BUDGET);
        return USAGE_ERR;
    }
    char err[1200];
    if (setup_vehicle(&s->c))
        return USAGE_ERR;
    /* the bounds: an option, else the vehicle file's [layout] key, else the documented default
     * (a resumed run: the checkpoint's) */
    int given[MS_VEH_LAYOUT_KEYS] = {of_given, or_given, gap_given};
    const char *from[MS_VEH_LAYOUT_KEYS] = {"default", "default", "default"};
    double *dst[MS_VEH_LAYOUT_KEYS] = {&s->bo.overhang_front_m, &s->bo.overhang_rear_m, &s->bo.wheel_gap_m};
    ms_veh_layout lay;
    memset(&lay, 0, sizeof lay);
    if (s->c.vehicle_path && !s->c.resume_dir) {
        ms_vehicle_params tmp = ms_vehicle_ref8x8;
        if (ms_vehfile_load_layout(s->c.vehicle_path, &tmp, &lay, err, sizeof err)) {
            fprintf(stderr, "steeropt: --vehicle: %s\n", err);
            return USAGE_ERR;
        }
    }
    for (int k = 0; k < MS_VEH_LAYOUT_KEYS && !s->c.resume_dir; k++) {
        if (given[k])
            from[k] = "option";
        else if (lay.has[k]) {
            *dst[k] = lay.value[k];
            from[k] = "vehicle file";
        }
    }
    if (!s->c.resume_dir)
        snprintf(s->bounds_from, sizeof s->bounds_from, "overhang_front_m %s, overhang_rear_m %s, wheel_gap_m %s",
                 from[0], from[1], from[2]);
    ms_turn_opts to;
    ms_turn_opts_default(&to);
    if (ms_prob_axles_init(&s->x, s->c.vehicle, &to, s->b1, s->angles_fixed ? s->fixed_mdeg : NULL, &s->bo, err,
                           sizeof err)) {
        fprintf(stderr, "steeropt axles: %s\n", err);
        return USAGE_ERR;
    }
    if (s->angles_fixed) {
        /* the held angles must suit the vehicle's steering before the run */
        ms_steer_cfg cfg;
        ms_cfg_result cres;
        if (ms_steercfg_for_vehicle(s->c.vehicle, s->fixed_mdeg, &cfg, &cres) != MS_CFG_OK) {
            ms_steercfg_error_text(&cfg, &cres, err, sizeof err);
            fprintf(stderr, "steeropt axles: the held angles: %s\n", err);
            return USAGE_ERR;
        }
    }
    s->threads = s->c.threads ? s->c.threads : ms_ga_pool_cores();
    set_reference(s);
    if (s->dlc_constraint && !s->c.resume_dir) {
        if (!s->dlc_budget) {
            fprintf(stderr, "steeropt axles: --dlc-constraint needs a lane-change search of the reference layout "
                            "(allowed: --dlc-budget 200 .. 10000000, not 0)\n");
            return USAGE_ERR;
        }
        if (!s->c.quiet)
            fprintf(stderr, "lane-change search of the reference layout for the constraint's function (at most %"
                            PRIu64 " lane changes)\n", s->dlc_budget);
        if (search_layout(s, s->ref_pos, s->ref_mdeg, &s->s_ref) || !s->s_ref.r.passed) {
            fprintf(stderr, "steeropt axles: --dlc-constraint: the reference layout does not pass the lane change "
                            "within --dlc-budget %" PRIu64 " (cost %.1f mm): no function to hold; allowed: a larger "
                            "--dlc-budget\n", s->dlc_budget, s->s_ref.r.cost_mm);
            return 1;
        }
        s->lp_c = s->s_ref.lp;
    }
    if (s->dlc_constraint) {
        ms_dlc_opts o;
        dlc_opts(&o);
        o.stop_after_course = true; /* the cost is complete once every corner has left the course */
        ms_prob_axles_set_dlc_check(&s->x, &s->lp_c, &o);
    }
    ms_ga_problem p;
    ms_prob_axles_problem(&s->x, &p);
    app a;
    if (app_init(&a, "axles", &s->c, &p, s->angles_fixed ? ms_axles_gene_name_fixed : ms_axles_gene_name_angles,
                 axles_report, s))
        return 1;
    a.files[0] = "axles.csv";
    a.files[1] = "axles.svg";
    char ang[160] = "optimised";
    if (s->angles_fixed) {
        const int32_t *m = s->fixed_mdeg;
        snprintf(ang, sizeof ang, "%d,%d,%d,%d,%d,%d,%d,%d", (int)m[0], (int)m[1], (int)m[2], (int)m[3], (int)m[4],
                 (int)m[5], (int)m[6], (int)m[7]);
    }
    if (add_extra(&a, "angles", "%s", ang) || add_extra(&a, "bias", "%.17g", s->b1) ||
        add_extra(&a, "overhang_front_m", "%.17g", s->bo.overhang_front_m) ||
        add_extra(&a, "overhang_rear_m", "%.17g", s->bo.overhang_rear_m) ||
        add_extra(&a, "wheel_gap_m", "%.17g", s->bo.wheel_gap_m) ||
        add_extra(&a, "dlc_budget", "%" PRIu64, s->dlc_budget) ||
        add_extra(&a, "dlc_margin_mm", "%.17g", s->margin_mm) || add_extra(&a, "sens_points", "%u", s->sens_points) ||
        add_extra(&a, "fd_step_mm", "%.17g", s->fd_step_mm) || add_extra(&a, "bounds_from", "%s", s->bounds_from) ||
        add_extra(&a, "dlc_constraint", "%d", s->dlc_constraint))
        return 1;
    if (s->dlc_constraint) {
        double v[MS_LANE_N_PARAMS];
        ms_lane_params_to_array(&s->lp_c, v);
        if (add_extra(&a, "dlc_constraint_params", "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", v[0], v[1], v[2],
                      v[3], v[4], v[5], v[6], v[7]))
            return 1;
    }
    return run_ga(&a, &s->c, "build/steeropt-axles");
}
