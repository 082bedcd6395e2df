/* ms_report.h - the maneuver reports of steersim and steerplant.
 *
 * Both programs print their turn and lane-change figures through these
 * functions, so the key=value lines (and their number formats) cannot drift
 * apart: the HIL test compares `radius_mm=` / `cost=` lines of the two as text.
 */
#ifndef MS_REPORT_H
#define MS_REPORT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "ms_dlc.h"
#include "ms_turn.h"

/* Wheel index w (0 = L1, 1 = R1, 2 = L2, ...) as "L1".."R8", "-" when out of range; returns buf. */
const char *ms_report_wheel_name(int w, char *buf, size_t n);

/* Steady-turn report on o: key=value lines, then a human table.  When the
 * window is not steady and !allow_unsteady only the diagnosis lines are
 * printed and a message naming prog goes to stderr.  Returns the exit status
 * for it: 0 steady, 3 not steady. */
int ms_report_turn(FILE *o, const char *prog, const ms_turn_opts *opts, const ms_turn_result *r,
                   bool allow_unsteady);

/* Lane-change report (dlc or slc by opts->single) on o: key=value lines, then a human table. */
void ms_report_dlc(FILE *o, const ms_dlc_opts *opts, const ms_lane_params *lp, const ms_dlc_result *r);

#endif
