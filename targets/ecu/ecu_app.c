/* ecu_app.c - see ecu_app.h. */
#include "ecu_app.h"

ms_node_init_result ecu_app_init(ecu_app *a, const ms_steer_cfg *cfg, const ms_steer_params *par,
                                 const ms_node_cfg *ncfg)
{
    return ms_node_runner_init(a, cfg, par, ncfg);
}

size_t ecu_app_period(ecu_app *a, const ms_hal *hal, uint64_t now_us, uint32_t periods_elapsed, size_t max_rx)
{
    if (periods_elapsed > 1u)
        ms_node_note_overrun(&a->node);   /* the previous period overran its deadline */
    if (hal != NULL)
        (void)ms_node_runner_receive(a, hal, now_us, max_rx, false);
    return ms_node_runner_step(a, hal, now_us, NULL, NULL);
}
