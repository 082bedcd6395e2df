/* ecu_app.h - one period of the steering node over any ms_hal (board-independent).
 *
 * The production image's main loop (ecu_main.c) calls ecu_app_period() once
 * per SysTick period; the host test (tests/ecu/test_ecu_app.c) calls it with
 * the bxCAN driver on the register model, so the loop itself is tested.  The
 * period is the node runner's (targets/node/ms_node_runner.h), the one steerd
 * runs too.
 */
#ifndef ECU_APP_H
#define ECU_APP_H

#include <stddef.h>
#include <stdint.h>

#include "ms_hal.h"
#include "ms_node.h"
#include "ms_node_runner.h"

typedef ms_node_runner ecu_app;

/* Initialise the node (see ms_node_init). */
ms_node_init_result ecu_app_init(ecu_app *a, const ms_steer_cfg *cfg, const ms_steer_params *par,
                                 const ms_node_cfg *ncfg);

/* One period at now_us (the HAL's clock): missed periods (periods_elapsed > 1)
 * noted to the node for its status frame, then up to max_rx received frames
 * into the node and one node step with its frames to the HAL
 * (ms_node_runner_receive, ms_node_runner_step).  hal == NULL: no CAN (the
 * node still steps; every frame counts as failed).  Returns the number of
 * frames the step produced. */
size_t ecu_app_period(ecu_app *a, const ms_hal *hal, uint64_t now_us, uint32_t periods_elapsed, size_t max_rx);

#endif
