/* ms_front_html.h - the report page of a radius/slip front: one self-contained HTML file.
 *
 * No external resource of any kind (no script, style, font or image by URL): inline CSS, inline
 * SVG, one inline script.  The page shows
 *   - the front (curb-to-curb radius against maximum tire slip, inline SVG): every point drawn
 *     and numbered, coloured by its lane-change verdict (passed, failed, not checked), the
 *     original configuration and the bias-sweep results marked, the hypervolume's reference;
 *   - a table of every point (radius, slip, the eight angles, the lane-change verdict and its
 *     figures), sortable by any column (click its header);
 *   - per point, on demand (click a point or a row), its angles and figures and its steady-turn
 *     and lane-change plots (sim/ms_plots.h, kept in <template> elements until asked for).
 * Without script the front, the table and the figures are all there (only sorting and the plots
 * need it).  The script checks the page itself once loaded: every point drawn inside the plot,
 * a table row and both plot templates per point, each column sortable, a plot opened, no script
 * error; it writes the result into <pre id="selfcheck"> ("selfcheck result=ok points=N ..."), which
 * a headless browser's --dump-dom reads (tests/ga/test_front_html.sh).
 */
#ifndef MS_FRONT_HTML_H
#define MS_FRONT_HTML_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_dlc.h"
#include "ms_lanefn.h"
#include "ms_trace.h"
#include "ms_turn.h"
#include "ms_vehicle.h"

/* One front point as the page shows it. */
typedef struct {
    double radius_mm, max_slip_deg;   /* the objectives */
    double angles_deg[8];             /* maximum angles L1..L4, R1..R4, thesis signs */
    const ms_turn_result *turn;       /* its full steady turn */
    const ms_trace *turn_trace;       /* with_traces only */
    bool checked;                     /* it has a lane-change verdict: */
    bool dlc_passed;                  /* the verdict: that lane change is a clean pass with the margin asked for */
    const ms_dlc_result *dlc;         /* the searched function's whole lane change */
    const ms_trace *dlc_trace;        /* with_traces only */
    const ms_lane_params *lp;         /* the function (eq. 5.1) */
    int param_decimals;               /* 2 (the GA's grid) or 6 (refined) */
    uint32_t dlc_evaluations;         /* lane changes the search spent */
} ms_front_html_point;

/* A configuration marked beside the front (a bias-sweep result). */
typedef struct {
    double b1, radius_mm, max_slip_deg;
    bool on_front, dominated;         /* equal to a front point / dominated by one */
} ms_front_html_mark;

typedef struct {
    const char *title;
    const char *settings_text;        /* one line: how the front was made */
    const char *command;              /* the command line that made it (shown, may be NULL) */
    uint32_t n_points;
    double hypervolume, hv_ref_radius_mm, hv_ref_slip_deg;
    bool have_original;
    double orig_radius_mm, orig_slip_deg;
    const ms_front_html_mark *marks;
    uint32_t n_marks;
    const ms_vehicle_params *vp;
    double turn_window_start_s;
    /* Point k (0..n_points-1) into *out, with its traces when with_traces (the writer asks once
     * without, for the front and the table, then once with, for the plots; the data may be reused
     * between calls).  0, or -1 to abandon the page. */
    int (*point)(void *ctx, uint32_t k, int with_traces, ms_front_html_point *out);
    void *ctx;
} ms_front_html;

/* The page's front plot alone, as an SVG file (temp + rename; the points without their traces);
 * 0, or -1 with a message in err. */
int ms_front_svg_write(const char *path, const ms_front_html *h, char *err, size_t errlen);

/* Write the page to path (temp + rename); 0, or -1 with a message in err. */
int ms_front_html_write(const char *path, const ms_front_html *h, char *err, size_t errlen);

#endif
