/* ms_svg.c - the SVG plot writer (see ms_svg.h). */
#include "ms_svg.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <string.h>

static void out(ms_svg *s, const char *fmt, ...)
{
    if (s->failed || !s->f)
        return;
    va_list ap;
    va_start(ap, fmt);
    int n = vfprintf(s->f, fmt, ap);
    va_end(ap);
    if (n < 0)
        s->failed = true;
}

/* Text content and attribute values: escape the five XML specials. */
static void out_escaped(ms_svg *s, const char *t)
{
    for (const char *c = t ? t : ""; *c; c++) {
        switch (*c) {
        case '<': out(s, "&lt;"); break;
        case '>': out(s, "&gt;"); break;
        case '&': out(s, "&amp;"); break;
        case '"': out(s, "&quot;"); break;
        case '\'': out(s, "&apos;"); break;
        default:
            /* control characters are not allowed in XML 1.0 */
            if ((unsigned char)*c >= 0x20 || *c == '\n' || *c == '\t')
                out(s, "%c", *c);
        }
    }
}

static void copy_str(char *dst, size_t n, const char *src)
{
    size_t i = 0;
    for (; src && src[i] && i + 1 < n; i++)
        dst[i] = src[i];
    dst[i] = '\0';
}

static bool svg_head(ms_svg *s, int width_px, int height_px, const char *title);

bool ms_svg_open(ms_svg *s, const char *path, int width_px, int height_px, const char *title)
{
    memset(s, 0, sizeof *s);
    if (!path || strlen(path) >= MS_SVG_PATH_MAX || width_px <= 0 || height_px <= 0) {
        errno = path && strlen(path) >= MS_SVG_PATH_MAX ? ENAMETOOLONG : EINVAL;
        s->failed = true;
        return false;
    }
    if (ms_atomic_open(&s->file, path) != 0) {
        s->failed = true;
        return false;
    }
    s->f = s->file.f;
    s->coord_dec = 2;
    out(s, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    return svg_head(s, width_px, height_px, title);
}

bool ms_svg_open_stream(ms_svg *s, FILE *f, const char *id_prefix, int width_px, int height_px, const char *title)
{
    memset(s, 0, sizeof *s);
    if (!f || width_px <= 0 || height_px <= 0 || (id_prefix && strlen(id_prefix) >= sizeof s->id_prefix)) {
        s->failed = true;
        return false;
    }
    /* element ids must be unique in the page: letters, digits, '-' and '_' only */
    for (const char *c = id_prefix ? id_prefix : ""; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '-' ||
              *c == '_')) {
            s->failed = true;
            return false;
        }
    copy_str(s->id_prefix, sizeof s->id_prefix, id_prefix);
    s->coord_dec = 1; /* a page holds many plots: 0.1 px is finer than any screen */
    s->f = f;
    s->stream = true;
    return svg_head(s, width_px, height_px, title);
}

static bool svg_head(ms_svg *s, int width_px, int height_px, const char *title)
{
    out(s, "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" height=\"%d\" "
           "viewBox=\"0 0 %d %d\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n",
        width_px, height_px, width_px, height_px);
    out(s, "<title>");
    out_escaped(s, title);
    out(s, "</title>\n<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"white\"/>\n", width_px, height_px);
    return !s->failed;
}

static void end_panel(ms_svg *s)
{
    if (s->n_panels > 0)
        out(s, "</g>\n");
}

bool ms_svg_close(ms_svg *s)
{
    if (!s->f)
        return false;
    end_panel(s);
    out(s, "</svg>\n");
    s->f = NULL;
    if (s->stream)
        return !s->failed;
    if (s->failed) {
        ms_atomic_abort(&s->file);
        return false;
    }
    if (ms_atomic_commit(&s->file) != 0) {
        s->failed = true;
        return false;
    }
    return true;
}

void ms_svg_abort(ms_svg *s)
{
    if (s->f) {
        s->f = NULL;
        if (!s->stream)
            ms_atomic_abort(&s->file);
    }
    s->failed = true;
}

double ms_svg_px(const ms_svg *s, double x)
{
    return s->px + (x - s->x0) / (s->x1 - s->x0) * s->pw;
}

double ms_svg_py(const ms_svg *s, double y)
{
    return s->py + s->ph - (y - s->y0) / (s->y1 - s->y0) * s->ph;
}

/* Tick step: 1, 2 or 5 times a power of ten giving about n_target intervals. */
static double tick_step(double span, int n_target)
{
    double raw = span / n_target;
    double p = pow(10.0, floor(log10(raw)));
    double m = raw / p;
    double k = m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0;
    return k * p;
}

void ms_svg_nice_range(double *lo, double *hi)
{
    if (!isfinite(*lo) || !isfinite(*hi) || *lo > *hi) {
        *lo = 0.0;
        *hi = 1.0;
        return;
    }
    if (*hi - *lo < 1e-12 * (fabs(*lo) + fabs(*hi)) || *hi == *lo) {
        double d = *lo == 0.0 ? 1.0 : fabs(*lo) * 0.1;
        *lo -= d;
        *hi += d;
    }
    double st = tick_step(*hi - *lo, 6);
    *lo = floor(*lo / st + 1e-9) * st;
    *hi = ceil(*hi / st - 1e-9) * st;
}

void ms_svg_extend_range(double *lo, double *hi, const double *v, size_t stride, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        double a = v[i * stride];
        if (!isfinite(a))
            continue;
        if (!(a >= *lo))
            *lo = a;
        if (!(a <= *hi))
            *hi = a;
    }
}

static void fmt_tick(char *buf, size_t n, double v, double step)
{
    if (fabs(v) < step * 1e-6)
        v = 0.0;  /* no "-0" or "1e-17" */
    int dec = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (dec > 6)
        dec = 6;
    snprintf(buf, n, "%.*f", dec, v);
}

/* A grid line (light) and a tick mark (black) of the current panel. */
static void grid_and_tick(ms_svg *s, double gx1, double gy1, double gx2, double gy2, double tx1, double ty1,
                          double tx2, double ty2)
{
    out(s, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#dddddd\" stroke-width=\"1\"/>\n", gx1,
        gy1, gx2, gy2);
    out(s, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\" stroke-width=\"1\"/>\n", tx1,
        ty1, tx2, ty2);
}

/* The grid lines (pass 0) or the tick marks (pass 1) of an axis as one path (a page's plots: the same
 * lines, a tenth of the bytes of one element each). */
static void axis_path(ms_svg *s, bool y_axis, double lo, double hi, double step, int pass)
{
    const double px = s->px, py = s->py, pw = s->pw, ph = s->ph;
    const int d = s->coord_dec;
    out(s, "<path d=\"");
    for (int i = 0; i < 1000; i++) {
        const double v = (ceil(lo / step - 1e-9) + i) * step;
        if (v > hi + step * 1e-9)
            break;
        if (y_axis) {
            const double Y = ms_svg_py(s, v);
            if (pass == 0)
                out(s, "M%.*f %.*fH%.*f", d, px, d, Y, d, px + pw);
            else
                out(s, "M%.*f %.*fh5", d, px - 5, d, Y);
        } else {
            const double X = ms_svg_px(s, v);
            if (pass == 0)
                out(s, "M%.*f %.*fV%.*f", d, X, d, py, d, py + ph);
            else
                out(s, "M%.*f %.*fv5", d, X, d, py + ph);
        }
    }
    out(s, "\" fill=\"none\" stroke=\"%s\" stroke-width=\"1\"/>\n", pass == 0 ? "#dddddd" : "black");
}

/* Grid lines, tick marks and tick labels of the x axis (below the panel) or
 * the y axis (left of it): about n ticks over [lo, hi]. */
static void axis_ticks(ms_svg *s, bool y_axis, double lo, double hi, int n)
{
    const double step = tick_step(hi - lo, n);
    const double px = s->px, py = s->py, pw = s->pw, ph = s->ph;
    char buf[48];
    if (s->stream) {
        axis_path(s, y_axis, lo, hi, step, 0);
        axis_path(s, y_axis, lo, hi, step, 1);
        out(s, "<g text-anchor=\"%s\">\n", y_axis ? "end" : "middle");   /* the labels share it */
    }
    for (int i = 0; i < 1000; i++) {
        const double v = (ceil(lo / step - 1e-9) + i) * step;
        if (v > hi + step * 1e-9)
            break;
        fmt_tick(buf, sizeof buf, v, step);
        const int d = s->coord_dec;
        if (y_axis) {
            const double Y = ms_svg_py(s, v);
            if (!s->stream) {
                grid_and_tick(s, px, Y, px + pw, Y, px - 5, Y, px, Y);
                out(s, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\">%s</text>\n", px - 8, Y + 4, buf);
            } else {
                out(s, "<text x=\"%.*f\" y=\"%.*f\">%s</text>\n", d, px - 8, d, Y + 4, buf);
            }
        } else {
            const double X = ms_svg_px(s, v);
            if (!s->stream) {
                grid_and_tick(s, X, py, X, py + ph, X, py + ph, X, py + ph + 5);
                out(s, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%s</text>\n", X, py + ph + 18, buf);
            } else {
                out(s, "<text x=\"%.*f\" y=\"%.*f\">%s</text>\n", d, X, d, py + ph + 18, buf);
            }
        }
    }
    if (s->stream)
        out(s, "</g>\n");
}

void ms_svg_panel(ms_svg *s, double px, double py, double pw, double ph, double x0, double x1, double y0,
                  double y1, const char *title, const char *xlabel, const char *ylabel)
{
    end_panel(s);
    if (!(x1 > x0) || !isfinite(x0) || !isfinite(x1)) {
        x0 = 0.0;
        x1 = 1.0;
    }
    if (!(y1 > y0) || !isfinite(y0) || !isfinite(y1)) {
        y0 = 0.0;
        y1 = 1.0;
    }
    s->px = px; s->py = py; s->pw = pw; s->ph = ph;
    s->x0 = x0; s->x1 = x1; s->y0 = y0; s->y1 = y1;
    s->n_leg = 0;
    int id = ++s->n_panels;
    out(s, "<g id=\"%spanel%d\">\n", s->id_prefix, id);
    out(s, "<clipPath id=\"%sclip%d\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/></clipPath>\n", s->id_prefix, id,
        px, py, pw, ph);
    out(s, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"#fcfcfc\" stroke=\"none\"/>\n", px, py,
        pw, ph);

    axis_ticks(s, false, x0, x1, 8);
    axis_ticks(s, true, y0, y1, 6);
    out(s, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" stroke=\"black\" "
           "stroke-width=\"1\"/>\n", px, py, pw, ph);
    out(s, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\">", px + pw / 2,
        py - 8);
    out_escaped(s, title);
    out(s, "</text>\n<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">", px + pw / 2, py + ph + 36);
    out_escaped(s, xlabel);
    double yl = py + ph / 2, xl = px - 52;
    out(s, "</text>\n<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" transform=\"rotate(-90 %.2f %.2f)\">", xl, yl,
        xl, yl);
    out_escaped(s, ylabel);
    out(s, "</text>\n");
}

static void add_legend(ms_svg *s, const char *label, const char *color, const char *dash, ms_svg_leg_kind kind)
{
    if (!label || s->n_leg >= MS_SVG_LEGEND_MAX)
        return;
    ms_svg_leg *l = &s->leg[s->n_leg++];
    copy_str(l->label, sizeof l->label, label);
    copy_str(l->color, sizeof l->color, color);
    copy_str(l->dash, sizeof l->dash, dash ? dash : "");
    l->kind = kind;
}

static void stroke_attrs(ms_svg *s, const char *color, double width_px, const char *dash)
{
    out(s, " fill=\"none\" stroke=\"");
    out_escaped(s, color);
    out(s, "\" stroke-width=\"%.2f\" stroke-linejoin=\"round\"", width_px);
    if (dash && *dash) {
        out(s, " stroke-dasharray=\"");
        out_escaped(s, dash);
        out(s, "\"");
    }
}

/* A number of tenths of a pixel, as short as SVG path data allows ("12", ".3", "-1.5"), after a separator
 * unless it starts with '-' or follows a command letter. */
static void put_tenths(ms_svg *s, long v, bool after_cmd)
{
    const long a = v < 0 ? -v : v;
    if (v >= 0 && !after_cmd)
        out(s, " ");
    if (v < 0)
        out(s, "-");
    if (a % 10 == 0)
        out(s, "%ld", a / 10);
    else if (a < 10)
        out(s, ".%ld", a % 10);
    else
        out(s, "%ld.%ld", a / 10, a % 10);
}

/* The simplified line of a page's plot (ms_svg_line in a stream): the points kept are drawn through
 * exactly (in tenths of a pixel) and every point dropped lies within MS_SVG_STREAM_TOL_PX of the
 * segment drawn over it, so nothing visible is lost. */
typedef struct {
    bool open, need_l, cmd;   /* a path is open; its "l" is still to come; the last thing written is it */
    long ax, ay;              /* the anchor: the last point written, in tenths of a pixel */
    double axd, ayd;          /* the same point unrounded */
    size_t n;                 /* points pending since the anchor (the last is the candidate end) */
    double px[MS_SVG_STREAM_RUN], py[MS_SVG_STREAM_RUN];
} svg_run;

/* Distance of (qx, qy) to the segment (ax, ay)-(bx, by). */
static double seg_dist(double ax, double ay, double bx, double by, double qx, double qy)
{
    const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    double t = l2 > 0.0 ? ((qx - ax) * dx + (qy - ay) * dy) / l2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return hypot(qx - (ax + t * dx), qy - (ay + t * dy));
}

static void run_write(ms_svg *s, svg_run *r, double X, double Y)
{
    const long xi = lround(X * 10.0), yi = lround(Y * 10.0);
    if (xi != r->ax || yi != r->ay) {
        if (r->need_l) {
            out(s, "l");
            r->need_l = false;
            r->cmd = true;
        }
        put_tenths(s, xi - r->ax, r->cmd);
        put_tenths(s, yi - r->ay, false);
        r->cmd = false;
    }
    r->ax = xi;
    r->ay = yi;
    r->axd = X;
    r->ayd = Y;
}

/* the pending candidate end becomes the anchor */
static void run_flush(ms_svg *s, svg_run *r)
{
    if (r->n)
        run_write(s, r, r->px[r->n - 1], r->py[r->n - 1]);
    r->n = 0;
}

static void run_point(ms_svg *s, svg_run *r, double X, double Y)
{
    if (!r->open) {
        r->ax = lround(X * 10.0);
        r->ay = lround(Y * 10.0);
        r->axd = X;
        r->ayd = Y;
        out(s, "M%.1f %.1f", (double)r->ax / 10.0, (double)r->ay / 10.0);
        r->open = true;
        r->need_l = true;
        r->cmd = false;
        r->n = 0;
        return;
    }
    /* can the segment from the anchor to this point stand for every pending one? */
    bool ok = r->n < MS_SVG_STREAM_RUN;
    for (size_t i = 0; ok && i < r->n; i++)
        ok = seg_dist(r->axd, r->ayd, X, Y, r->px[i], r->py[i]) <= MS_SVG_STREAM_TOL_PX;
    if (!ok)
        run_flush(s, r);
    r->px[r->n] = X;
    r->py[r->n] = Y;
    r->n++;
}

static void run_end(ms_svg *s, svg_run *r)
{
    if (!r->open)
        return;
    run_flush(s, r);
    out(s, "\"/>\n");
    r->open = false;
}

static void stream_line(ms_svg *s, const double *x, size_t xs, const double *y, size_t ys, size_t n,
                        const char *color, double width_px, const char *dash)
{
    svg_run r;
    memset(&r, 0, sizeof r);
    for (size_t i = 0; i < n; i++) {
        const double a = x[i * xs], b = y[i * ys];
        if (!isfinite(a) || !isfinite(b)) {
            run_end(s, &r);
            continue;
        }
        double X = ms_svg_px(s, a), Y = ms_svg_py(s, b);
        X = X < -1e5 ? -1e5 : (X > 1e5 ? 1e5 : X);
        Y = Y < -1e5 ? -1e5 : (Y > 1e5 ? 1e5 : Y);
        if (!r.open) {
            out(s, "<path");
            stroke_attrs(s, color, width_px, dash);
            out(s, " d=\"");
        }
        run_point(s, &r, X, Y);
    }
    run_end(s, &r);
}

void ms_svg_line(ms_svg *s, const double *x, size_t xs, const double *y, size_t ys, size_t n, const char *color,
                 double width_px, const char *dash, const char *label)
{
    if (s->stream) {
        out(s, "<g clip-path=\"url(#%sclip%d)\">\n", s->id_prefix, s->n_panels);
        stream_line(s, x, xs, y, ys, n, color, width_px, dash);
        out(s, "</g>\n");
        add_legend(s, label, color, dash, MS_SVG_LEG_LINE);
        return;
    }
    bool open = false;
    double lx = 0.0, ly = 0.0;
    out(s, "<g clip-path=\"url(#%sclip%d)\">\n", s->id_prefix, s->n_panels);
    for (size_t i = 0; i < n; i++) {
        double a = x[i * xs], b = y[i * ys];
        if (!isfinite(a) || !isfinite(b)) {
            if (open)
                out(s, "\"/>\n");
            open = false;
            continue;
        }
        double X = ms_svg_px(s, a), Y = ms_svg_py(s, b);
        /* keep far-off points bounded so the numbers stay printable */
        if (X < -1e5) X = -1e5;
        if (X > 1e5) X = 1e5;
        if (Y < -1e5) Y = -1e5;
        if (Y > 1e5) Y = 1e5;
        if (!open) {
            out(s, "<polyline");
            stroke_attrs(s, color, width_px, dash);
            out(s, " points=\"%.*f,%.*f", s->coord_dec, X, s->coord_dec, Y);
            open = true;
            lx = X;
            ly = Y;
            continue;
        }
        /* thin the points: sub-0.3-px steps are invisible, except the last point */
        if (fabs(X - lx) < 0.3 && fabs(Y - ly) < 0.3 && i + 1 < n)
            continue;
        out(s, " %.*f,%.*f", s->coord_dec, X, s->coord_dec, Y);
        lx = X;
        ly = Y;
    }
    if (open)
        out(s, "\"/>\n");
    out(s, "</g>\n");
    add_legend(s, label, color, dash, MS_SVG_LEG_LINE);
}

void ms_svg_band(ms_svg *s, double x0, double x1, double ylo, double yhi, const char *fill, double opacity,
                 const char *label)
{
    double X0 = ms_svg_px(s, x0), X1 = ms_svg_px(s, x1), Y0 = ms_svg_py(s, yhi), Y1 = ms_svg_py(s, ylo);
    out(s, "<rect clip-path=\"url(#%sclip%d)\" x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"",
        s->id_prefix, s->n_panels, fmin(X0, X1), fmin(Y0, Y1), fabs(X1 - X0), fabs(Y1 - Y0));
    out_escaped(s, fill);
    out(s, "\" fill-opacity=\"%.3f\" stroke=\"none\"/>\n", opacity);
    add_legend(s, label, fill, NULL, MS_SVG_LEG_BAND);
}

static void marker_at(ms_svg *s, double X, double Y, const char *color, char shape, double r)
{
    if (shape == 'o') {
        out(s, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"", X, Y, r);
        stroke_attrs(s, color, 1.5, NULL);
        out(s, "/>\n");
    } else {
        out(s, "<path d=\"M%.2f %.2fL%.2f %.2fM%.2f %.2fL%.2f %.2f\"", X - r, Y - r, X + r, Y + r, X - r, Y + r,
            X + r, Y - r);
        stroke_attrs(s, color, 1.5, NULL);
        out(s, "/>\n");
    }
}

void ms_svg_markers(ms_svg *s, const double *x, size_t xs, const double *y, size_t ys, size_t n, const char *color,
                    char shape, double size_px, const char *label)
{
    out(s, "<g clip-path=\"url(#%sclip%d)\">\n", s->id_prefix, s->n_panels);
    for (size_t i = 0; i < n; i++) {
        double a = x[i * xs], b = y[i * ys];
        if (isfinite(a) && isfinite(b))
            marker_at(s, ms_svg_px(s, a), ms_svg_py(s, b), color, shape, size_px / 2);
    }
    out(s, "</g>\n");
    add_legend(s, label, color, shape == 'o' ? "o" : "x", MS_SVG_LEG_MARK);
}

void ms_svg_circle(ms_svg *s, double cx, double cy, double r, const char *color, const char *dash,
                   const char *label)
{
    if (!isfinite(cx) || !isfinite(cy) || !isfinite(r) || r <= 0.0)
        return;
    double rx = r / (s->x1 - s->x0) * s->pw, ry = r / (s->y1 - s->y0) * s->ph;
    out(s, "<ellipse clip-path=\"url(#%sclip%d)\" cx=\"%.2f\" cy=\"%.2f\" rx=\"%.2f\" ry=\"%.2f\"", s->id_prefix, s->n_panels,
        ms_svg_px(s, cx), ms_svg_py(s, cy), rx, ry);
    stroke_attrs(s, color, 1.5, dash);
    out(s, "/>\n");
    add_legend(s, label, color, dash, MS_SVG_LEG_LINE);
}

void ms_svg_text(ms_svg *s, double x, double y, const char *anchor, const char *text)
{
    out(s, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"", ms_svg_px(s, x), ms_svg_py(s, y));
    out_escaped(s, anchor ? anchor : "start");
    out(s, "\">");
    out_escaped(s, text);
    out(s, "</text>\n");
}

static double legend_width(const ms_svg *s)
{
    size_t longest = 0;
    for (int i = 0; i < s->n_leg; i++)
        if (strlen(s->leg[i].label) > longest)
            longest = strlen(s->leg[i].label);
    return 40.0 + 7.0 * (double)longest;
}

void ms_svg_legend(ms_svg *s, int where)
{
    double w = legend_width(s);
    ms_svg_legend_at(s, where == 1 ? s->px + 8 : s->px + s->pw - w - 8, s->py + 8);
}

void ms_svg_text_px(ms_svg *s, double x_px, double y_px, const char *anchor, double size_px, const char *text)
{
    out(s, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"%.1f\" text-anchor=\"", x_px, y_px, size_px);
    out_escaped(s, anchor ? anchor : "start");
    out(s, "\">");
    out_escaped(s, text);
    out(s, "</text>\n");
}

void ms_svg_legend_at(ms_svg *s, double x, double y)
{
    if (s->n_leg == 0)
        return;
    double w = legend_width(s), h = 8.0 + 16.0 * s->n_leg;
    out(s, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"white\" fill-opacity=\"0.85\" "
           "stroke=\"#888888\"/>\n", x, y, w, h);
    for (int i = 0; i < s->n_leg; i++) {
        const ms_svg_leg *l = &s->leg[i];
        double ly = y + 12.0 + 16.0 * i;
        if (l->kind == MS_SVG_LEG_BAND) {
            out(s, "<rect x=\"%.2f\" y=\"%.2f\" width=\"22\" height=\"10\" fill=\"", x + 6, ly - 5);
            out_escaped(s, l->color);
            out(s, "\" fill-opacity=\"0.5\"/>\n");
        } else if (l->kind == MS_SVG_LEG_MARK) {
            marker_at(s, x + 17, ly, l->color, l->dash[0] == 'o' ? 'o' : 'x', 4);
        } else {
            out(s, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"", x + 6, ly, x + 28, ly);
            stroke_attrs(s, l->color, 2.0, l->dash);
            out(s, "/>\n");
        }
        out(s, "<text x=\"%.2f\" y=\"%.2f\">", x + 34, ly + 4);
        out_escaped(s, l->label);
        out(s, "</text>\n");
    }
}
