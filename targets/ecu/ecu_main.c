/* ecu_main.c - the production ECU image: one steering-node step per SysTick period.
 *
 * Per period: service the CAN controller (TX timeouts, error state), hand every
 * received frame to the node with its receive time, run exactly one
 * ms_node_step() (E2E checks happened in ms_node_rx, the core's supervision
 * drives the safe state), send the frames it produced, and report TX
 * failures, bus errors and missed periods back to the node so they appear in
 * its status frame.  Integer only; no malloc, no semihosting, no stdio.
 */
#include <stdint.h>

#include "ecu_board.h"
#include "ecu_cm.h"
#include "ecu_tick.h"
#include "bxcan/ms_bxcan.h"
#include "ms_config.h"
#include "ms_hal.h"
#include "ms_node.h"
#include "ms_proto.h"
#include "ms_steer.h"

/* Caller-owned state of the node (about 1 KiB): static, not on the stack. */
static ms_node node;

static void run(const ms_hal *hal, bool can_ok)
{
    uint32_t seen = ecu_tick_count();
    uint32_t bus_events = 0;
    for (;;) {
        while (ecu_tick_count() == seen)
            ecu_wfi();
        const uint32_t now_tick = ecu_tick_count();
        if (now_tick - seen > 1u)
            ms_node_note_overrun(&node);   /* the last step overran its period */
        seen = now_tick;
        const uint32_t now_us = (uint32_t)ecu_tick_now_us();

        if (can_ok) {
            ms_bxcan_poll(ecu_board_can());
            ms_can_frame f;
            /* Bounded: at most the ring's content of this period. */
            for (unsigned i = 0; i < ECU_CAN_RX_RING && ms_hal_can_recv(hal, &f) == MS_HAL_OK; ++i)
                (void)ms_node_rx(&node, &f, (uint32_t)f.timestamp_us);
        }

        ms_can_frame out[MS_NODE_MAX_TX];
        const size_t n = ms_node_step(&node, now_us, out);
        for (size_t i = 0; i < n; ++i) {
            if (!can_ok || ms_hal_can_send(hal, &out[i]) != MS_HAL_OK)
                ms_node_note_tx_failure(&node);
        }

        ms_hal_errors e;
        if (can_ok && ms_hal_can_get_errors(hal, &e) == MS_HAL_OK) {
            const uint32_t events = e.error_passive + e.bus_off + e.tx_timeout;
            if (events != bus_events)
                ms_node_note_bus_error(&node);
            bus_events = events;
        }
    }
}

int main(void)
{
    const ms_steer_params *par = &ms_steer_params_default;
    if (ms_node_init(&node, &ms_cfg_original, par, &ms_node_cfg_default) != MS_NODE_OK)
        return 1;   /* the built-in configuration is checked by the host tests */
    if (!ecu_tick_start(ECU_CORE_HZ, par->step_us))
        return 2;
    ms_hal hal;
    /* A command frame not on the bus within one period is stale: abort it. */
    const bool can_ok = ecu_board_init(&hal, par->step_us) == MS_HAL_OK;
    if (can_ok) {
        const uint32_t rx_ids[2] = { MS_ID_DEMAND, MS_ID_SPEED };
        (void)ms_hal_can_set_filters(&hal, rx_ids, 2);
    }
    ecu_enable_irqs();
    /* Without CAN the node still steps: no demand arrives, the core's
     * supervision holds the safe state, and TX failures are counted. */
    run(&hal, can_ok);
    return 0;
}
