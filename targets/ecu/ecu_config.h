/* ecu_config.h - the production image's built-in configuration (in flash):
 * the vehicle's steering configuration, the steering core's parameters (step,
 * timeouts, speed limit and the steering strategy) and the node's settings.
 *
 * The steering strategy is chosen when the image is built,
 * `make ecu ECU_STRATEGY=fade|phase|locked` (default fade): the core's
 * parameter sets ms_steer_params_default, ms_steer_params_phase and
 * ms_steer_params_locked, the very ones steerd runs with when its node
 * configuration file says aws_strategy = fade|phase|locked (sim/ms_aws.h;
 * tests/ecu/test_ecu_app.c compares them bit for bit and runs the image's
 * period loop with each against steerd's node).
 */
#ifndef ECU_CONFIG_H
#define ECU_CONFIG_H

#include "ms_node.h"
#include "ms_steer.h"

/* Strategy ids of ECU_AWS_STRATEGY (the build's -D, from ECU_STRATEGY). */
enum { ECU_STRATEGY_FADE = 0, ECU_STRATEGY_PHASE = 1, ECU_STRATEGY_LOCKED = 2, ECU_STRATEGY_COUNT = 3 };

/* The built-in parameter set of strategy id (ECU_STRATEGY_*); NULL for another id. */
const ms_steer_params *ecu_config_params_for(unsigned strategy);

/* The image's configuration: the reference 8x8 (ms_cfg_original), the
 * parameters of the strategy it was built with, the default node settings. */
const ms_steer_cfg *ecu_config_steer(void);
const ms_steer_params *ecu_config_params(void);
const ms_node_cfg *ecu_config_node(void);

#endif
