/* ms_steer_provider.c - the in-process steering provider. */
#include "ms_steer_provider.h"

#include <stddef.h>

ms_steer_params ms_steer_provider_params(uint32_t period_us)
{
    return ms_steer_provider_params_from(NULL, period_us);
}

ms_steer_params ms_steer_provider_params_from(const ms_steer_params *base, uint32_t period_us)
{
    ms_steer_params par = base ? *base : ms_steer_params_default;
    par.step_us = period_us;
    if (par.demand_timeout_us < 5u * period_us)
        par.demand_timeout_us = 5u * period_us;
    if (par.speed_timeout_us < 5u * period_us)
        par.speed_timeout_us = 5u * period_us;
    return par;
}

int ms_steer_provider_core(void *ctx, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out)
{
    if (!ctx)
        return -1;
    ms_steer_step((ms_steer *)ctx, in, now_us, out);
    /* supervision statuses (safe state etc.) are the steering core's business:
     * the maneuver applies whatever command the core gives, as a vehicle would */
    return 0;
}
