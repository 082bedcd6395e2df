/* ecu_board.h - the board HAL of the production ECU image (STM32F4-class part).
 *
 * What a board provides to the steering node: a monotonic clock (SysTick,
 * ecu_tick.h) and one CAN controller (bxCAN CAN1 through hal/bxcan), bundled
 * as an ms_hal.  To port to another MCU, replace this file (see docs/ecu.md):
 * clock and pin set-up, a CAN driver behind ms_hal_ops, the interrupt hooks.
 */
#ifndef ECU_BOARD_H
#define ECU_BOARD_H

#include <stdint.h>

#include "bxcan/ms_bxcan.h"
#include "ms_hal.h"

/* Clocks.  Out of reset an STM32F4 runs from the 16 MHz HSI with APB1
 * undivided; a board that starts the PLL (e.g. 168 MHz core, 42 MHz APB1)
 * sets these to match: the CAN bit timing and the tick are derived from them. */
#ifndef ECU_CORE_HZ
#define ECU_CORE_HZ 16000000u
#endif
#ifndef ECU_APB1_HZ
#define ECU_APB1_HZ 16000000u
#endif
#define ECU_CAN_BITRATE 500000u
#define ECU_CAN_SAMPLE_POINT_PERMILLE 875u
#define ECU_CAN_RX_RING 32u       /* frames buffered between two steps */
#define ECU_CAN_TX_QUEUE 16u      /* a period's frames (MS_NODE_MAX_TX = 8) behind 3 mailboxes */

/* Peripheral addresses of STM32F405/407 (RM0090 2.3). */
#define ECU_CAN1_BASE 0x40006400u

/* Enable the clocks and pins of CAN1, initialise the controller and fill *hal.
 * Returns the driver's status (EIO: controller did not leave init mode, e.g. no
 * transceiver/bus). */
ms_hal_status ecu_board_init(ms_hal *hal, uint32_t tx_timeout_us);

/* The CAN device (for the periodic ms_bxcan_poll and statistics). */
ms_bxcan *ecu_board_can(void);

#endif
