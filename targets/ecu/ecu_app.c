/* ecu_app.c - see ecu_app.h. */
#include "ecu_app.h"

ms_node_init_result ecu_app_init(ecu_app *a, const ms_steer_cfg *cfg, const ms_steer_params *par,
                                 const ms_node_cfg *ncfg)
{
    a->bus_events = 0u;
    a->tx_failed = 0u;
    a->rx_handled = 0u;
    return ms_node_init(&a->node, cfg, par, ncfg);
}

size_t ecu_app_period(ecu_app *a, const ms_hal *hal, uint32_t now_us, uint32_t periods_elapsed,
                      size_t max_rx)
{
    if (periods_elapsed > 1u)
        ms_node_note_overrun(&a->node);   /* the previous period overran its deadline */

    if (hal != NULL) {
        ms_can_frame f;
        for (size_t i = 0; i < max_rx && ms_hal_can_recv(hal, &f) == MS_HAL_OK; ++i) {
            /* The node's clock is 32-bit wrap-safe microseconds: the low word
             * of the HAL's 64-bit clock.  0 = no timestamp: use the step time. */
            const uint32_t t = f.timestamp_us != 0u ? (uint32_t)f.timestamp_us : now_us;
            (void)ms_node_rx(&a->node, &f, t);
            a->rx_handled++;
        }
    }

    ms_can_frame out[MS_NODE_MAX_TX];
    const size_t n = ms_node_step(&a->node, now_us, out);
    for (size_t i = 0; i < n; ++i) {
        if (hal == NULL || ms_hal_can_send(hal, &out[i]) != MS_HAL_OK) {
            ms_node_note_tx_failure(&a->node);
            a->tx_failed++;
        }
    }

    ms_hal_errors e;
    if (hal != NULL && ms_hal_can_get_errors(hal, &e) == MS_HAL_OK) {
        const uint32_t events = e.error_passive + e.bus_off + e.tx_timeout;
        if (events != a->bus_events)
            ms_node_note_bus_error(&a->node);
        a->bus_events = events;
    }
    return n;
}
