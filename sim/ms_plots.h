/* ms_plots.h - the maneuver plots (self-contained SVG files, ms_svg.h).
 *
 * Lane change: the course (allowed band of every section, its edges), the
 * paths of the four body corners and of the CoG, every corner sample outside
 * its band marked with a red cross, the cost and verdict; below it time plots
 * of the steering percentage, lateral acceleration, roll, speed, slip angle
 * per wheel and normal force per wheel.
 *
 * Steady turn: the paths of every wheel centre (from the CoG pose and the axle
 * geometry), of the outer front curb point and of the CoG, drawn to scale
 * (equal axes), with the least-squares circles of the curb point and of the
 * CoG fitted over the analysis window; then the same time plots.
 *
 * All files are written to a temp file and renamed.  Heap use: one scratch
 * column per series while writing (freed before return).
 */
#ifndef MS_PLOTS_H
#define MS_PLOTS_H

#include <stddef.h>
#include <stdio.h>

#include "ms_dlc.h"
#include "ms_trace.h"
#include "ms_turn.h"
#include "ms_vehicle.h"

/* Lane-change plot of a recorded run to path; returns 0, or -1 with a message in err. */
int ms_plot_dlc_svg(const char *path, const ms_trace *tr, const ms_dlc_result *res, const ms_vehicle_params *vp,
                    const char *title, char *err, size_t errlen);

/* Steady-turn plot of a recorded run (window from window_start_s) to path; 0, or -1 with err. */
int ms_plot_turn_svg(const char *path, const ms_trace *tr, const ms_turn_result *res,
                     const ms_vehicle_params *vp, double window_start_s, const char *title, char *err,
                     size_t errlen);

/* The same plots as an <svg> element written into the open stream f (an HTML page), element ids
 * prefixed by id_prefix (ms_svg_open_stream); 0, or -1 with err. */
int ms_plot_dlc_svg_stream(FILE *f, const char *id_prefix, const ms_trace *tr, const ms_dlc_result *res, const ms_vehicle_params *vp,
                           const char *title, char *err, size_t errlen);
int ms_plot_turn_svg_stream(FILE *f, const char *id_prefix, const ms_trace *tr, const ms_turn_result *res, const ms_vehicle_params *vp,
                            double window_start_s, const char *title, char *err, size_t errlen);

#endif
