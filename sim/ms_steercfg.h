/* ms_steercfg.h - the one path from maximum wheel angles to the steering
 * configuration the core runs with, for every program.
 *
 * Maximum angles come in the thesis's sign convention, millidegrees, in the
 * gene order L1..Ln, R1..Rn (METHOD.md 1.1, 4): from `--angles` on a command
 * line (degrees), from a steering-configuration file (`--config`,
 * sim/ms_cfgfile.h) or from steerd's node settings (`max_angles_mdeg`).  One
 * range policy for all of them: every maximum within +-90 deg
 * (MS_MAXANGLE_LIMIT_MDEG) to a resolution of 0.001 deg (values with more
 * decimals are refused, not rounded); the vehicle's mechanical stops then
 * decide (ms_config_validate names the field).  The conversion to ISO 8855
 * signs is ms_config_from_thesis_mdeg (core), applied here and nowhere else.
 *
 * Error messages name the option or field, the value and what is allowed; the
 * caller prefixes its program name.
 */
#ifndef MS_STEERCFG_H
#define MS_STEERCFG_H

#include <stddef.h>
#include <stdint.h>

#include "ms_config.h"
#include "ms_steer.h"
#include "ms_vehicle.h"

/* |maximum angle| allowed anywhere a maximum is read, millidegrees (90 deg). */
#define MS_MAXANGLE_LIMIT_MDEG 90000

/* One maximum angle in degrees (a number, within +-90, at most 3 decimals) to
 * millidegrees; 0, or -1 when it is not allowed. */
int ms_maxangle_deg_to_mdeg(double deg, int32_t *mdeg);

/* Apply the 2*cfg->n_axles maxima (thesis signs, mdeg, L1..Ln, R1..Rn) to cfg:
 * ISO signs via ms_config_from_thesis_mdeg; an axle whose two maxima are 0
 * becomes unsteered, any other steered. */
void ms_steercfg_apply(ms_steer_cfg *cfg, const int32_t *thesis_mdeg);

/* The steering configuration of a vehicle: ms_cfg_original with the vehicle's
 * axle count, positions and tracks (rounded to the mm), the rear half of the
 * axles low-speed-only, and the maxima of thesis_mdeg (ms_steercfg_apply);
 * with an axle count other than 4 every wheel gets axle 1's mechanical stop.
 * Returns MS_CFG_OK or the validation error (also in *cres). */
ms_cfg_error ms_steercfg_for_vehicle(const ms_vehicle_params *vp, const int32_t *thesis_mdeg, ms_steer_cfg *cfg,
                                     ms_cfg_result *cres);

/* `--angles` text: exactly 2*n_axles comma-separated degrees (the policy
 * above) into mdeg; 0, or -1 with a message naming --angles in err. */
int ms_steercfg_parse_deg(const char *text, unsigned n_axles, int32_t *mdeg, char *err, size_t errlen);

/* `max_angles_mdeg` text: exactly 2*n_axles comma-separated integers (mdeg,
 * within +-MS_MAXANGLE_LIMIT_MDEG; blanks after commas allowed); 0, or -1 with
 * "N values given, M expected ..." or "'TEXT' is not ..." in err. */
int ms_steercfg_parse_mdeg(const char *text, unsigned n_axles, int32_t *mdeg, char *err, size_t errlen);

/* A program's maximum angles: --angles TEXT (angles != NULL) or --config FILE
 * (config != NULL), not both; with neither, default_mdeg (NULL: an error asking
 * for one of them).  n_axles is the vehicle's.  0, or -1 with a message in err. */
int ms_steercfg_from_args(const char *angles, const char *config, unsigned n_axles, const int32_t *default_mdeg,
                          int32_t *mdeg, char *err, size_t errlen);

/* A validation failure as one line: the field, what is wrong and, for a
 * maximum beyond its wheel's stop, the angles and the stops in degrees. */
void ms_steercfg_error_text(const ms_steer_cfg *cfg, const ms_cfg_result *cres, char *buf, size_t n);

/* The steering core of an in-process maneuver (a simulator, the local plant):
 * the vehicle's configuration with these maxima (for_vehicle), the default
 * parameters for a steering period of period_us (ms_steer_provider_params), the
 * core initialised.  MS_CFG_OK, or the configuration error in *cres
 * (MS_CFG_OK with *core_rc != MS_STEER_OK when the core refused the params). */
ms_cfg_error ms_steercfg_local_core(const ms_vehicle_params *vp, const int32_t *thesis_mdeg, uint32_t period_us,
                                    ms_steer_cfg *cfg, ms_cfg_result *cres, ms_steer *core,
                                    ms_steer_init_result *core_rc);

/* The same with the core's parameters from base (its steering strategy, speed
 * limit and timeouts; ms_steer_provider_params_from; NULL = the defaults). */
ms_cfg_error ms_steercfg_local_core_with(const ms_vehicle_params *vp, const int32_t *thesis_mdeg, uint32_t period_us,
                                         const ms_steer_params *base, ms_steer_cfg *cfg, ms_cfg_result *cres,
                                         ms_steer *core, ms_steer_init_result *core_rc);

#endif
