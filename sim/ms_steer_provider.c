/* ms_steer_provider.c - the in-process steering provider. */
#include "ms_steer_provider.h"

int ms_steer_provider_core(void *ctx, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out)
{
    if (!ctx)
        return -1;
    ms_steer_step((ms_steer *)ctx, in, now_us, out);
    /* supervision statuses (safe state etc.) are the steering core's business:
     * the maneuver applies whatever command the core gives, as a vehicle would */
    return 0;
}
