/* ms_node_runner.c - the steering node over a HAL, see ms_node_runner.h. */
#include "ms_node_runner.h"

ms_node_init_result ms_node_runner_init(ms_node_runner *r, const ms_steer_cfg *cfg, const ms_steer_params *par,
                                        const ms_node_cfg *ncfg)
{
    r->bus_events = 0u;
    r->tx_failed = 0u;
    r->tx_sent = 0u;
    r->rx_handled = 0u;
    r->have_can_state = false;
    r->can_state = MS_CAN_ERROR_ACTIVE;
    return ms_node_init(&r->node, cfg, par, ncfg);
}

ms_node_runner_rx ms_node_runner_receive(ms_node_runner *r, const ms_hal *hal, uint64_t now_us, size_t max_rx,
                                         bool stop_at_demand)
{
    ms_node_runner_rx res = { 0u, false, 0u };
    ms_can_frame f;
    while (res.taken < max_rx && ms_hal_can_recv(hal, &f) == MS_HAL_OK) {
        const uint64_t t = ms_node_runner_rx_time(&f, now_us);
        /* The node's clock is 32-bit wrap-safe microseconds: the low word. */
        const ms_node_rx_result rx = ms_node_rx(&r->node, &f, (uint32_t)t);
        r->rx_handled++;
        res.taken++;
        if (stop_at_demand && rx.kind == MS_NODE_RX_DEMAND) {
            res.demand = true;
            res.demand_rx_us = t;
            break;
        }
    }
    return res;
}

size_t ms_node_runner_step(ms_node_runner *r, const ms_hal *hal, uint64_t now_us, ms_node_runner_sent_fn sent,
                           void *sent_ctx)
{
    ms_can_frame out[MS_NODE_MAX_TX];
    const size_t n = ms_node_step(&r->node, (uint32_t)now_us, out);
    for (size_t i = 0; i < n; ++i) {
        if (hal != NULL && ms_hal_can_send(hal, &out[i]) == MS_HAL_OK) {
            r->tx_sent++;
            if (sent)
                sent(sent_ctx, &out[i]);
        } else {
            ms_node_note_tx_failure(&r->node);
            r->tx_failed++;
        }
    }
    if (hal != NULL) {
        ms_hal_errors e;
        if (ms_hal_can_get_errors(hal, &e) == MS_HAL_OK) {
            const uint32_t events = e.error_passive + e.bus_off + e.tx_timeout;
            if (events != r->bus_events)
                ms_node_note_bus_error(&r->node);
            r->bus_events = events;
        }
        r->have_can_state = ms_hal_can_state(hal, &r->can_state) == MS_HAL_OK;
    }
    return n;
}
