/* ms_plots.c - maneuver plots (see ms_plots.h). */
#include "ms_plots.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_circle.h"
#include "ms_svg.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define G_MPS2 9.80665
#define RAD2DEG (180.0 / M_PI)

static const char *const axle_color[MS_MAX_AXLES] = {
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"
};
static const char *const corner_color[4] = { "#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd" };

/* Scratch columns: one heap array per series, all freed together. */
typedef struct {
    double *col[64];
    int n;
    size_t len;
    bool oom;
} cols;

static double *new_col(cols *c)
{
    if (c->n >= 64) {
        c->oom = true;
        return NULL;
    }
    double *p = malloc((c->len ? c->len : 1) * sizeof *p);
    if (!p) {
        c->oom = true;
        return NULL;
    }
    c->col[c->n++] = p;
    return p;
}

static void free_cols(cols *c)
{
    for (int i = 0; i < c->n; i++)
        free(c->col[i]);
    c->n = 0;
}

/* A column of the trace: field at byte offset `off` of each sample (a double), times `scale`. */
static double *trace_col(cols *c, const ms_trace *tr, size_t off, double scale)
{
    double *p = new_col(c);
    if (!p)
        return NULL;
    for (size_t i = 0; i < tr->n; i++) {
        double v;
        memcpy(&v, (const char *)&tr->buf[i] + off, sizeof v);
        p[i] = v * scale;
    }
    return p;
}

#define COL(c, tr, field, scale) trace_col((c), (tr), offsetof(ms_trace_sample, field), (scale))

static void wheel_name(char *buf, size_t n, unsigned w)
{
    snprintf(buf, n, "%c%u", (w & 1u) ? 'R' : 'L', (w / 2u) % 100u + 1u);
}

typedef struct {
    const double *v;
    const char *label;
    const char *color;
    const char *dash;
} series;

/* One time panel: all series against t, y range from the data (1-2-5 rounded). */
static void time_panel(ms_svg *s, double px, double py, double pw, double ph, const double *t, size_t n,
                       double t_end, const char *title, const char *ylabel, const series *sr, int ns, int legend_where)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < ns; i++)
        ms_svg_extend_range(&lo, &hi, sr[i].v, 1, n);
    ms_svg_nice_range(&lo, &hi);
    ms_svg_panel(s, px, py, pw, ph, 0.0, t_end, lo, hi, title, "time t (s)", ylabel);
    for (int i = 0; i < ns; i++)
        ms_svg_line(s, t, 1, sr[i].v, 1, n, sr[i].color, 1.3, sr[i].dash, sr[i].label);
    ms_svg_legend(s, legend_where);
}

/* The per-wheel series of one trace array field (slip or Fz). */
static int wheel_series(cols *c, const ms_trace *tr, size_t off, double scale, series *sr, char names[][8])
{
    unsigned nw = 2u * tr->n_axles;
    int ns = 0;
    for (unsigned w = 0; w < nw && w < MS_MAX_WHEELS; w++) {
        double *v = trace_col(c, tr, off + w * sizeof(double), scale);
        if (!v)
            return ns;
        wheel_name(names[w], 8, w);
        sr[ns].v = v;
        sr[ns].label = names[w];
        sr[ns].color = axle_color[w / 2u];
        sr[ns].dash = (w & 1u) ? "5 3" : NULL;
        ns++;
    }
    return ns;
}

/* The normal-force panel: the per-wheel series, and a marker on the zero line (in the wheel's
 * axle colour, x left, o right) at every sample where that wheel is off the ground. */
static void fz_panel(ms_svg *s, cols *c, const ms_trace *tr, double px, double py, double pw, double ph,
                     const double *t, double t_end, const series *sr, int ns)
{
    size_t n = tr->n;
    double lo = 0.0, hi = -INFINITY;
    for (int i = 0; i < ns; i++)
        ms_svg_extend_range(&lo, &hi, sr[i].v, 1, n);
    ms_svg_nice_range(&lo, &hi);
    ms_svg_panel(s, px, py, pw, ph, 0.0, t_end, lo, hi, "Tire normal force per wheel (0 = lift-off)", "time t (s)",
                 "Fz (kN)");
    for (int i = 0; i < ns; i++)
        ms_svg_line(s, t, 1, sr[i].v, 1, n, sr[i].color, 1.3, sr[i].dash, sr[i].label);
    double *lt = new_col(c), *lz = new_col(c);
    if (lt && lz) {
        for (unsigned w = 0; w < 2u * tr->n_axles && w < MS_MAX_WHEELS; w++) {
            size_t nl = 0;
            for (size_t i = 0; i < n; i++)
                if (((unsigned)tr->buf[i].lifted >> w) & 1u) {
                    lt[nl] = t[i];
                    lz[nl++] = 0.0;
                }
            char lab[40];
            snprintf(lab, sizeof lab, "%c%u off the ground", (w & 1u) ? 'R' : 'L', w / 2u + 1u);
            if (nl)
                ms_svg_markers(s, lt, 1, lz, 1, nl, axle_color[w / 2u], (w & 1u) ? 'o' : 'x', 6, lab);
        }
    }
    ms_svg_legend(s, 0);
}

/* The eight time panels shared by both maneuvers, in two columns from y0. */
static void time_panels(ms_svg *s, cols *c, const ms_trace *tr, double y0)
{
    size_t n = tr->n;
    double *t = COL(c, tr, t_s, 1.0);
    double *pct = COL(c, tr, steer_pct, 1.0);
    double *ayc = COL(c, tr, lat_acc_cog_mps2, 1.0 / G_MPS2);
    double *ayb = COL(c, tr, lat_acc_body_mps2, 1.0 / G_MPS2);
    double *roll = COL(c, tr, roll_rad, RAD2DEG);
    double *yr = COL(c, tr, yaw_rate_radps, RAD2DEG);
    double *v = COL(c, tr, speed_mps, 3.6);
    double *thr = COL(c, tr, throttle, 100.0);
    if (c->oom || n == 0)
        return;
    double t_end = t[n - 1];
    const double L = 80, R = 660, W = 470, H = 210, DY = 290;
    char names[3][MS_MAX_WHEELS][8];
    series sr[MS_MAX_WHEELS];
    int ns;

    sr[0] = (series){ pct, "front-left / its maximum", "#1f77b4", NULL };
    time_panel(s, L, y0, W, H, t, n, t_end, "Steering percentage", "steer (%)", sr, 1, 0);
    ns = wheel_series(c, tr, offsetof(ms_trace_sample, steer_rad), RAD2DEG, sr, names[0]);
    time_panel(s, R, y0, W, H, t, n, t_end, "Wheel steer angles (commanded, ISO: + = left)", "angle (deg)", sr,
               ns, 0);

    sr[0] = (series){ ayc, "CoG, horizontal frame", "#1f77b4", NULL };
    sr[1] = (series){ ayb, "body-fixed accelerometer", "#d62728", "5 3" };
    time_panel(s, L, y0 + DY, W, H, t, n, t_end, "Lateral acceleration", "a_y (g)", sr, 2, 0);
    sr[0] = (series){ roll, "body roll (+ = right side down)", "#1f77b4", NULL };
    time_panel(s, R, y0 + DY, W, H, t, n, t_end, "Roll angle", "roll (deg)", sr, 1, 0);

    ns = wheel_series(c, tr, offsetof(ms_trace_sample, slip_rad), RAD2DEG, sr, names[1]);
    time_panel(s, L, y0 + 2 * DY, W, H, t, n, t_end, "Tire lateral slip angle per wheel", "slip (deg)", sr, ns, 0);
    ns = wheel_series(c, tr, offsetof(ms_trace_sample, fz_n), 1e-3, sr, names[2]);
    fz_panel(s, c, tr, R, y0 + 2 * DY, W, H, t, t_end, sr, ns);

    sr[0] = (series){ yr, "yaw rate", "#1f77b4", NULL };
    time_panel(s, L, y0 + 3 * DY, W, H, t, n, t_end, "Yaw rate", "r (deg/s)", sr, 1, 0);
    sr[0] = (series){ v, "speed (km/h)", "#1f77b4", NULL };
    sr[1] = (series){ thr, "throttle demand (%)", "#2ca02c", "5 3" };
    time_panel(s, R, y0 + 3 * DY, W, H, t, n, t_end, "Speed and throttle", "km/h, %", sr, 2, 0);
}

#define TIME_PANELS_HEIGHT (4 * 290.0)

#define CLEARANCE_PANEL_HEIGHT 290.0

/* Clearance of each body corner to the nearer edge of its lane over time (mm; gaps while the
 * corner is outside the course's x-range), with the zero line: below it the corner is outside. */
static void clearance_panel(ms_svg *s, cols *c, const ms_trace *tr, const ms_course *co, double y0)
{
    size_t n = tr->n;
    double *t = COL(c, tr, t_s, 1.0);
    double *cl[4];
    for (int k = 0; k < 4; k++)
        cl[k] = new_col(c);
    if (c->oom || n == 0)
        return;
    double lo = 0.0, hi = 0.0;
    for (int k = 0; k < 4; k++) {
        for (size_t i = 0; i < n; i++) {
            double m;
            cl[k][i] = ms_course_clearance_m(co, tr->buf[i].corner_x_m[k], tr->buf[i].corner_y_m[k], &m)
                           ? 1000.0 * fmax(m, -1e4)
                           : NAN;
        }
        ms_svg_extend_range(&lo, &hi, cl[k], 1, n);
    }
    if (hi > 1000.0)
        hi = 1000.0;   /* the margins that matter are small: more than 1 m is off the top */
    ms_svg_nice_range(&lo, &hi);
    ms_svg_panel(s, 80, y0, 1050, 210, 0.0, t[n - 1], lo, hi,
                 "Clearance of the body corners to the nearer lane edge (negative = outside; above 1 m off scale)",
                 "time t (s)", "clearance (mm)");
    const double zx[2] = { 0.0, t[n - 1] }, zy[2] = { 0.0, 0.0 };
    ms_svg_line(s, zx, 1, zy, 1, 2, "#333333", 1.0, "4 3", "lane edge");
    static const char *const lab[4] = { "FL", "FR", "RL", "RR" };
    for (int k = 0; k < 4; k++)
        ms_svg_line(s, t, 1, cl[k], 1, n, corner_color[k], 1.3, NULL, lab[k]);
    ms_svg_legend(s, 0);
}

static int finish(ms_svg *s, cols *c, const char *path, char *err, size_t errlen)
{
    if (c->oom) {
        free_cols(c);
        ms_svg_abort(s);
        snprintf(err, errlen, "%s: out of memory for the plot columns", path);
        return -1;
    }
    free_cols(c);
    if (!ms_svg_close(s)) {
        snprintf(err, errlen, "%s: write failed (file not created): %s", path, ms_atomic_strerror(errno));
        return -1;
    }
    return 0;
}

/* The document into the file at path, or into the stream f when path is NULL. */
static bool open_doc(ms_svg *s, const char *path, FILE *f, const char *id_prefix, int width, int height,
                     const char *title)
{
    return path ? ms_svg_open(s, path, width, height, title)
                : ms_svg_open_stream(s, f, id_prefix, width, height, title);
}

static int plot_dlc(const char *path, FILE *stream, const char *idp, const ms_trace *tr, const ms_dlc_result *res,
                    const ms_vehicle_params *vp, const char *title, char *err, size_t errlen);
static int plot_turn(const char *path, FILE *stream, const char *idp, const ms_trace *tr, const ms_turn_result *res,
                     const ms_vehicle_params *vp, double window_start_s, const char *title, char *err, size_t errlen);

int ms_plot_dlc_svg(const char *path, const ms_trace *tr, const ms_dlc_result *res, const ms_vehicle_params *vp,
                    const char *title, char *err, size_t errlen)
{
    return plot_dlc(path, NULL, NULL, tr, res, vp, title, err, errlen);
}

int ms_plot_dlc_svg_stream(FILE *f, const char *id_prefix, const ms_trace *tr, const ms_dlc_result *res, const ms_vehicle_params *vp,
                           const char *title, char *err, size_t errlen)
{
    return plot_dlc(NULL, f, id_prefix, tr, res, vp, title, err, errlen);
}

int ms_plot_turn_svg(const char *path, const ms_trace *tr, const ms_turn_result *res,
                     const ms_vehicle_params *vp, double window_start_s, const char *title, char *err,
                     size_t errlen)
{
    return plot_turn(path, NULL, NULL, tr, res, vp, window_start_s, title, err, errlen);
}

int ms_plot_turn_svg_stream(FILE *f, const char *id_prefix, const ms_trace *tr, const ms_turn_result *res, const ms_vehicle_params *vp,
                            double window_start_s, const char *title, char *err, size_t errlen)
{
    return plot_turn(NULL, f, id_prefix, tr, res, vp, window_start_s, title, err, errlen);
}

static int plot_dlc(const char *path, FILE *stream, const char *idp, const ms_trace *tr, const ms_dlc_result *res,
                    const ms_vehicle_params *vp, const char *title, char *err, size_t errlen)
{
    if (!path)
        path = "(stream)";
    (void)vp;
    if (!tr || tr->n == 0) {
        snprintf(err, errlen, "%s: no trace samples to plot", path);
        return -1;
    }
    const ms_course *co = &res->course;
    const double top_h = 360.0;
    const int height = (int)(50 + top_h + 90 + CLEARANCE_PANEL_HEIGHT + TIME_PANELS_HEIGHT);
    ms_svg s;
    if (!open_doc(&s, stream ? NULL : path, stream, idp, 1200, height, title)) {
        snprintf(err, errlen, "%s: cannot create: %s", path, ms_atomic_strerror(errno));
        return -1;
    }
    cols c = { .len = tr->n };
    size_t n = tr->n;

    /* course window: from 15 m before the start to 15 m after the end */
    double x0 = co->start_x_m - 15.0, x1 = co->end_x_m + 15.0;
    double y0 = co->sec[0].y_lo_m - 1.5, y1 = co->sec[MS_SEC_OFFSET].y_hi_m + 1.5;
    ms_svg_nice_range(&y0, &y1);
    char ttl[160];
    snprintf(ttl, sizeof ttl, "%s course: cost = %.0f mm (every %.0f ms, 4 corners) - %s",
             co->n_sec == 3 ? "Single lane change" : "NATO double lane change", res->cost_mm,
             MS_DLC_COST_DT_S * 1e3, res->passed ? "PASSED" : "FAILED");
    char xl[160];
    snprintf(xl, sizeof xl, "ground x (m); CoG starts at x = 0, course at x = %.1f m; B = %.2f m, L = %.2f m, "
             "W1 = %.2f m, W2 = %.2f m", co->start_x_m, co->b_m, co->span_m, co->w1_m, co->w2_m);
    ms_svg_panel(&s, 80, 50, 1060, top_h, x0, x1, y0, y1, ttl, xl, "y (m, lateral scale exaggerated)");
    for (int i = 0; i < co->n_sec; i++)
        ms_svg_band(&s, co->sec[i].x0_m, co->sec[i].x1_m, co->sec[i].y_lo_m, co->sec[i].y_hi_m, "#2ca02c", 0.13,
                    i == 0 ? "allowed band" : NULL);
    /* band edges as one stepped line each (lower, upper) */
    double ex[2 * MS_COURSE_SECTIONS], elo[2 * MS_COURSE_SECTIONS], ehi[2 * MS_COURSE_SECTIONS];
    for (int i = 0; i < co->n_sec; i++) {
        ex[2 * i] = co->sec[i].x0_m;
        ex[2 * i + 1] = co->sec[i].x1_m;
        elo[2 * i] = elo[2 * i + 1] = co->sec[i].y_lo_m;
        ehi[2 * i] = ehi[2 * i + 1] = co->sec[i].y_hi_m;
    }
    size_t ne = (size_t)(2 * co->n_sec);
    ms_svg_line(&s, ex, 1, elo, 1, ne, "#333333", 1.5, NULL, "band edge");
    ms_svg_line(&s, ex, 1, ehi, 1, ne, "#333333", 1.5, NULL, NULL);
    /* cones at the ends of the lanes (entry, offset, exit), as the course is laid out */
    double cx[24], cy[24];
    size_t nc = 0;
    for (int i = 0; i < co->n_sec; i += 2) {
        for (int e = 0; e < 2; e++) {
            double xx = e ? co->sec[i].x1_m : co->sec[i].x0_m;
            cx[nc] = xx; cy[nc++] = co->sec[i].y_lo_m;
            cx[nc] = xx; cy[nc++] = co->sec[i].y_hi_m;
        }
    }
    ms_svg_markers(&s, cx, 1, cy, 1, nc, "#ff7f0e", 'o', 7, "cone (lane end)");

    double *px = COL(&c, tr, x_m, 1.0), *py = COL(&c, tr, y_m, 1.0);
    double *kx[4], *ky[4];
    for (int k = 0; k < 4; k++) {
        kx[k] = trace_col(&c, tr, offsetof(ms_trace_sample, corner_x_m) + (size_t)k * sizeof(double), 1.0);
        ky[k] = trace_col(&c, tr, offsetof(ms_trace_sample, corner_y_m) + (size_t)k * sizeof(double), 1.0);
    }
    double *vx = new_col(&c), *vy = new_col(&c);
    if (!c.oom) {
        static const char *const lab[4] = { "corner FL", "corner FR", "corner RL", "corner RR" };
        for (int k = 0; k < 4; k++)
            ms_svg_line(&s, kx[k], 1, ky[k], 1, n, corner_color[k], 1.2, NULL, lab[k]);
        ms_svg_line(&s, px, 1, py, 1, n, "#000000", 1.2, "6 3", "CoG");
        size_t nv = 0;
        for (size_t i = 0; i < n; i++)
            for (int k = 0; k < 4; k++)
                if (ms_course_violation_m(co, kx[k][i], ky[k][i]) > 0.0) {
                    vx[nv] = kx[k][i];
                    vy[nv] = ky[k][i];
                    if (++nv >= n)
                        i = n;   /* scratch full: enough marks to see */
                    break;
                }
        ms_svg_markers(&s, vx, 1, vy, 1, nv, "#d62728", 'x', 7, "outside the band");
        /* where the margin was smallest (or the excursion worst), and where the first wheel lifted */
        if (res->cost.have_clearance) {
            double mx = res->cost.min_clearance_x_m, my = res->cost.min_clearance_y_m;
            snprintf(ttl, sizeof ttl, "%s %.1f mm (%s, t = %.2f s)",
                     res->cost.min_clearance_mm >= 0.0 ? "min clearance" : "worst excursion",
                     res->cost.min_clearance_mm, ms_course_corner_name(res->cost.min_clearance_corner),
                     res->min_clearance_t_s);
            ms_svg_markers(&s, &mx, 1, &my, 1, 1, res->cost.min_clearance_mm >= 0.0 ? "#2ca02c" : "#d62728", 'o',
                           12, ttl);
        }
        size_t il = n;
        for (size_t i = 0; i < n && il == n; i++)
            if (tr->buf[i].lifted)
                il = i;
        if (il < n) {
            char wl[8];
            wheel_name(wl, sizeof wl, res->lift_off_wheel >= 0 ? (unsigned)res->lift_off_wheel : 0u);
            snprintf(ttl, sizeof ttl, "CoG when %s left the ground (t = %.2f s)", wl, res->lift_off_t_s);
            ms_svg_markers(&s, &px[il], 1, &py[il], 1, 1, "#8c564b", 'o', 10, ttl);
        }
        ms_svg_legend_at(&s, 90, 58);
        snprintf(ttl, sizeof ttl,
                 "max steer %.0f %%, max a_y %.2f g, max roll %.1f deg, min Fz %.0f N%s, max slip %.1f deg",
                 res->max_steer_pct, res->max_lat_acc_g, res->max_roll_deg, res->min_fz_n,
                 res->lift_off ? " (lift-off)" : "", res->max_slip_deg);
        ms_svg_text_px(&s, 80 + 530, 50 + top_h + 56, "middle", 12, ttl);
        clearance_panel(&s, &c, tr, co, 50 + top_h + 90);
        time_panels(&s, &c, tr, 50 + top_h + 90 + CLEARANCE_PANEL_HEIGHT);
    }
    return finish(&s, &c, path, err, errlen);
}

/* Grow the smaller of the two data ranges so one metre is as long on both axes. */
static void equal_axes(double pw, double ph, double *x0, double *x1, double *y0, double *y1)
{
    double sx = (*x1 - *x0) / pw, sy = (*y1 - *y0) / ph;
    if (sx > sy) {
        double m = 0.5 * (*y0 + *y1), h = 0.5 * sx * ph;
        *y0 = m - h;
        *y1 = m + h;
    } else {
        double m = 0.5 * (*x0 + *x1), h = 0.5 * sy * pw;
        *x0 = m - h;
        *x1 = m + h;
    }
}

static int plot_turn(const char *path, FILE *stream, const char *idp, const ms_trace *tr, const ms_turn_result *res,
                     const ms_vehicle_params *vp, double window_start_s, const char *title, char *err, size_t errlen)
{
    if (!path)
        path = "(stream)";
    if (!tr || tr->n == 0) {
        snprintf(err, errlen, "%s: no trace samples to plot", path);
        return -1;
    }
    const double top = 660.0;
    const int height = (int)(50 + top + 90 + TIME_PANELS_HEIGHT);
    ms_svg s;
    if (!open_doc(&s, stream ? NULL : path, stream, idp, 1200, height, title)) {
        snprintf(err, errlen, "%s: cannot create: %s", path, ms_atomic_strerror(errno));
        return -1;
    }
    size_t n = tr->n;
    cols c = { .len = n };
    unsigned na = tr->n_axles < vp->n_axles ? tr->n_axles : vp->n_axles;
    double *px = COL(&c, tr, x_m, 1.0), *py = COL(&c, tr, y_m, 1.0), *yaw = COL(&c, tr, yaw_rad, 1.0);
    int outer = res->left_turn ? MS_RIGHT : MS_LEFT;
    double *kx = trace_col(&c, tr, offsetof(ms_trace_sample, curb_x_m) + (size_t)outer * sizeof(double), 1.0);
    double *ky = trace_col(&c, tr, offsetof(ms_trace_sample, curb_y_m) + (size_t)outer * sizeof(double), 1.0);
    double *wx[MS_MAX_WHEELS], *wy[MS_MAX_WHEELS];
    for (unsigned w = 0; w < 2 * na; w++) {
        wx[w] = new_col(&c);
        wy[w] = new_col(&c);
    }
    if (c.oom)
        return finish(&s, &c, path, err, errlen);

    /* wheel centres from the CoG pose and the axle geometry (roll ignored: plan view) */
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (unsigned w = 0; w < 2 * na; w++) {
        double ax = (double)vp->axle[w / 2].x_m;
        double ay = ((w & 1u) ? -0.5 : 0.5) * (double)vp->axle[w / 2].track_m;
        for (size_t i = 0; i < n; i++) {
            double cs = cos(yaw[i]), sn = sin(yaw[i]);
            wx[w][i] = px[i] + cs * ax - sn * ay;
            wy[w][i] = py[i] + sn * ax + cs * ay;
        }
        ms_svg_extend_range(&x0, &x1, wx[w], 1, n);
        ms_svg_extend_range(&y0, &y1, wy[w], 1, n);
    }
    ms_svg_extend_range(&x0, &x1, kx, 1, n);
    ms_svg_extend_range(&y0, &y1, ky, 1, n);

    /* least-squares circles over the window: the outer curb point and the CoG */
    ms_circle_fit fk, fc;
    ms_circle_fit_reset(&fk);
    ms_circle_fit_reset(&fc);
    for (size_t i = 0; i < n; i++) {
        if (tr->buf[i].t_s < window_start_s)
            continue;
        ms_circle_fit_add(&fk, kx[i], ky[i]);
        ms_circle_fit_add(&fc, px[i], py[i]);
    }
    double rk = NAN, ckx = NAN, cky = NAN, rc = NAN, ccx = NAN, ccy = NAN;
    bool ok_k = ms_circle_fit_solve(&fk, &rk, &ckx, &cky) == MS_CIRCLE_OK;
    bool ok_c = ms_circle_fit_solve(&fc, &rc, &ccx, &ccy) == MS_CIRCLE_OK;
    if (ok_k) {
        double cxv[2] = { ckx - rk, ckx + rk }, cyv[2] = { cky - rk, cky + rk };
        ms_svg_extend_range(&x0, &x1, cxv, 1, 2);
        ms_svg_extend_range(&y0, &y1, cyv, 1, 2);
    }
    double m = 0.05 * fmax(x1 - x0, y1 - y0);
    x0 -= m; x1 += m; y0 -= m; y1 += m;
    const double PW = 640, PH = 640;
    equal_axes(PW, PH, &x0, &x1, &y0, &y1);
    ms_svg_panel(&s, 80, 50, PW, PH, x0, x1, y0, y1, "Steady turn: paths to scale (ground frame)", "x (m)",
                 "y (m)");
    char names[MS_MAX_WHEELS][8];
    for (unsigned w = 0; w < 2 * na; w++) {
        wheel_name(names[w], sizeof names[w], w);
        ms_svg_line(&s, wx[w], 1, wy[w], 1, n, axle_color[w / 2], 1.0, (w & 1u) ? "5 3" : NULL, names[w]);
    }
    ms_svg_line(&s, kx, 1, ky, 1, n, "#000000", 1.6, NULL, "curb point (outer front)");
    ms_svg_line(&s, px, 1, py, 1, n, "#7f7f7f", 1.2, "2 2", "CoG");
    if (ok_k)
        ms_svg_circle(&s, ckx, cky, rk, "#e377c2", "8 4", "LSQ circle, curb point");
    if (ok_c)
        ms_svg_circle(&s, ccx, ccy, rc, "#17becf", "8 4", "LSQ circle, CoG");
    if (ok_k)
        ms_svg_markers(&s, &ckx, 1, &cky, 1, 1, "#e377c2", 'x', 10, "circle centre");
    ms_svg_legend_at(&s, 760, 50);

    char line[160];
    double ty = 50 + 16.0 * 16 + 40;
    snprintf(line, sizeof line, "window %.1f .. %.1f s (circles fitted there)", window_start_s,
             tr->buf[n - 1].t_s);
    ms_svg_text_px(&s, 760, ty, "start", 13, line);
    snprintf(line, sizeof line, "curb-to-curb radius, 3-point: %.1f mm", res->radius_mm);
    ms_svg_text_px(&s, 760, ty + 20, "start", 13, line);
    snprintf(line, sizeof line, "curb-to-curb radius, least squares: %.1f mm", res->radius_lsq_mm);
    ms_svg_text_px(&s, 760, ty + 40, "start", 13, line);
    snprintf(line, sizeof line, "CoG radius, least squares: %.1f mm", res->radius_cog_mm);
    ms_svg_text_px(&s, 760, ty + 60, "start", 13, line);
    char wn[8] = "?";
    if (res->max_slip_wheel >= 0)
        wheel_name(wn, sizeof wn, (unsigned)res->max_slip_wheel);
    snprintf(line, sizeof line, "max |slip| %.2f deg (%s)", res->max_slip_deg, wn);
    ms_svg_text_px(&s, 760, ty + 80, "start", 13, line);
    snprintf(line, sizeof line, "lateral acc. %.3f g (CoG), %.3f g (body)", res->lat_acc_cog_g,
             res->lat_acc_body_g);
    ms_svg_text_px(&s, 760, ty + 100, "start", 13, line);
    snprintf(line, sizeof line, "roll %.2f deg, %s", res->roll_deg, res->steady ? "steady" : "NOT steady");
    ms_svg_text_px(&s, 760, ty + 120, "start", 13, line);

    time_panels(&s, &c, tr, 50 + top + 90);
    return finish(&s, &c, path, err, errlen);
}
