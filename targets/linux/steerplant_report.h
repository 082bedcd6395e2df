/* steerplant_report.h - steerplant's configuration defaults and maneuver reports.
 *
 * The report keys (and their number formats) are steersim's, so a HIL test
 * can compare `radius_mm=` / `max_slip_deg=` lines of both programs as text.
 */
#ifndef STEERPLANT_REPORT_H
#define STEERPLANT_REPORT_H

#include <stdbool.h>
#include <stdio.h>

#include "ms_dlc.h"
#include "ms_turn.h"

/* The original configuration of METHOD.md 1.1, thesis-sign millidegrees L1..L4, R1..R4. */
extern const int32_t plant_original_mdeg[8];

/* Steering configuration of vehicle vp from thesis-sign maxima (NULL: the original one). */
ms_cfg_error plant_steer_cfg(const ms_vehicle_params *vp, const int32_t *thesis_mdeg,
                             ms_steer_cfg *cfg, ms_cfg_result *cres);

/* The default lane-change parameters (steersim's). */
void plant_default_lane(ms_lane_params *lp, bool single);

/* Print the steady-turn report (key=value lines, then a human table); returns
 * steersim's exit status for it (0, or 3 when not steady). */
int plant_print_turn(FILE *o, const ms_turn_opts *opts, const ms_turn_result *r, bool allow_unsteady);

/* Print the lane-change report. */
void plant_print_dlc(FILE *o, const ms_dlc_opts *opts, const ms_lane_params *lp, const ms_dlc_result *r);

#endif
