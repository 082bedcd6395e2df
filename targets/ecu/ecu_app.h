/* ecu_app.h - one period of the steering node over any ms_hal (board-independent).
 *
 * The production image's main loop (ecu_main.c) calls ecu_app_period() once
 * per SysTick period; the host test (tests/ecu/test_ecu_app.c) calls it with
 * the bxCAN driver on the register model, so the loop itself is tested.
 */
#ifndef ECU_APP_H
#define ECU_APP_H

#include <stddef.h>
#include <stdint.h>

#include "ms_hal.h"
#include "ms_node.h"

typedef struct {
    ms_node node;
    uint32_t bus_events;      /* error_passive + bus_off + tx_timeout last seen */
    uint32_t tx_failed;       /* frames the HAL refused (also noted to the node) */
    uint32_t rx_handled;      /* frames handed to ms_node_rx */
} ecu_app;

/* Initialise the node (see ms_node_init). */
ms_node_init_result ecu_app_init(ecu_app *a, const ms_steer_cfg *cfg, const ms_steer_params *par,
                                 const ms_node_cfg *ncfg);

/* One period at now_us: up to max_rx received frames into the node (their
 * receive timestamps as rx time), one ms_node_step, its frames to the HAL;
 * refused frames, new error-passive/bus-off/TX-timeout events and missed
 * periods (periods_elapsed > 1) are noted to the node for its status frame.
 * hal == NULL: no CAN (the node still steps; every frame counts as failed).
 * Returns the number of frames the step produced. */
size_t ecu_app_period(ecu_app *a, const ms_hal *hal, uint32_t now_us, uint32_t periods_elapsed,
                      size_t max_rx);

#endif
