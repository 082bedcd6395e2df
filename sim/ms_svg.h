/* ms_svg.h - a small self-contained SVG plot writer (no dependency beyond libc).
 *
 * A document holds one or more panels (plot areas).  A panel maps a data
 * rectangle onto a pixel rectangle and draws its frame, grid, ticks with
 * 1-2-5 spacing, tick labels, axis labels with units and a title.  Series are
 * then drawn in data coordinates and clipped to the panel: lines (NaN breaks a
 * line), filled bands, markers, circles, text.  Each series with a label gets
 * a legend entry; ms_svg_legend() draws the current panel's legend.
 *
 * The file is written to a temp file next to <path> (ms_atomic_file.h) and
 * renamed onto <path> by ms_svg_close(), so a reader never sees a half-written plot.  Errors are
 * sticky: after the first failed write every call is a no-op and
 * ms_svg_close() reports the failure (and removes the temp file).
 */
#ifndef MS_SVG_H
#define MS_SVG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "ms_atomic_file.h"

#define MS_SVG_PATH_MAX MS_ATOMIC_PATH_MAX
#define MS_SVG_LEGEND_MAX 16
#define MS_SVG_LABEL_MAX 64

typedef enum { MS_SVG_LEG_LINE = 0, MS_SVG_LEG_BAND = 1, MS_SVG_LEG_MARK = 2 } ms_svg_leg_kind;

typedef struct {
    char label[MS_SVG_LABEL_MAX];
    char color[24];
    char dash[16];
    ms_svg_leg_kind kind;
} ms_svg_leg;

typedef struct {
    FILE *f;                /* == file.f while open (or the caller's stream) */
    ms_atomic_file file;
    bool stream;            /* writing into a caller's stream (ms_svg_open_stream) */
    char id_prefix[24];     /* before every element id (several plots in one page) */
    int coord_dec;          /* decimals of a line's pixel coordinates: 2 in a file, 1 in a stream */
    bool failed;
    int n_panels;
    /* current panel: pixel rectangle and data rectangle */
    double px, py, pw, ph;
    double x0, x1, y0, y1;
    int n_leg;
    ms_svg_leg leg[MS_SVG_LEGEND_MAX];
} ms_svg;

/* Create the temp file for path and write the document header (width x height px, a title); false on failure. */
bool ms_svg_open(ms_svg *s, const char *path, int width_px, int height_px, const char *title);

/* The same document written into the caller's open stream (an <svg> element inside an HTML page:
 * no XML declaration), every element id prefixed by id_prefix (letters, digits, '-', '_'; at most 23;
 * NULL = none) so that several plots in one page keep distinct ids; ms_svg_close ends the element
 * and leaves the stream open. */
bool ms_svg_open_stream(ms_svg *s, FILE *f, const char *id_prefix, int width_px, int height_px, const char *title);

/* Finish the document and rename it onto its path; false if any write failed (temp file removed). */
bool ms_svg_close(ms_svg *s);

/* Abandon the document: close and remove the temp file. */
void ms_svg_abort(ms_svg *s);

/* Start a panel at pixel rectangle (px, py, pw, ph) showing data [x0,x1] x [y0,y1]; draws axes and labels. */
void ms_svg_panel(ms_svg *s, double px, double py, double pw, double ph, double x0, double x1, double y0,
                  double y1, const char *title, const char *xlabel, const char *ylabel);

/* Widen [*lo, *hi] to 1-2-5 tick multiples (and to a non-empty range when lo == hi or not finite). */
void ms_svg_nice_range(double *lo, double *hi);

/* Grow [*lo, *hi] by the finite values v[0], v[stride], ... (n values). */
void ms_svg_extend_range(double *lo, double *hi, const double *v, size_t stride, size_t n);

/* A line in a stream (a page's plot) is simplified: every point it drops lies within this distance
 * (plus the 0.05 px rounding of the segment's ends) of the segment drawn over it, and the points kept
 * are drawn to the nearest tenth of a pixel (ms_svg_line); at most MS_SVG_STREAM_RUN points stand
 * behind one segment. */
#define MS_SVG_STREAM_TOL_PX 0.1
#define MS_SVG_STREAM_RUN 64

/* Polyline through (x[i*xs], y[i*ys]), i < n, clipped to the panel; NaN breaks it; label NULL = no legend.
 * In a file every point at least 0.3 px from the last one drawn is a vertex (2 decimals); in a stream
 * (ms_svg_open_stream) the line is one path simplified within MS_SVG_STREAM_TOL_PX, its vertices in
 * tenths of a pixel, and the panels' grid lines and tick marks are one path per axis. */
void ms_svg_line(ms_svg *s, const double *x, size_t xs, const double *y, size_t ys, size_t n, const char *color,
                 double width_px, const char *dash, const char *label);

/* Filled rectangle [x0,x1] x [ylo,yhi] in data units (a lane band); label NULL = no legend. */
void ms_svg_band(ms_svg *s, double x0, double x1, double ylo, double yhi, const char *fill, double opacity,
                 const char *label);

/* Markers ("x" cross or "o" circle) at the points; label NULL = no legend. */
void ms_svg_markers(ms_svg *s, const double *x, size_t xs, const double *y, size_t ys, size_t n, const char *color,
                    char shape, double size_px, const char *label);

/* Circle of centre (cx, cy) and radius r in data units (an ellipse if the panel's scales differ). */
void ms_svg_circle(ms_svg *s, double cx, double cy, double r, const char *color, const char *dash,
                   const char *label);

/* Text at a data point (anchor "start", "middle" or "end"). */
void ms_svg_text(ms_svg *s, double x, double y, const char *anchor, const char *text);

/* Draw the legend of the current panel in its top-right corner (where = 0) or top-left (where = 1). */
void ms_svg_legend(ms_svg *s, int where);

/* Draw the legend of the current panel with its top-left corner at pixel (x_px, y_px). */
void ms_svg_legend_at(ms_svg *s, double x_px, double y_px);

/* Text at a pixel position (anchor "start", "middle" or "end"; size in px). */
void ms_svg_text_px(ms_svg *s, double x_px, double y_px, const char *anchor, double size_px, const char *text);

/* Pixel coordinates of a data point in the current panel. */
double ms_svg_px(const ms_svg *s, double x);
double ms_svg_py(const ms_svg *s, double y);

#endif
