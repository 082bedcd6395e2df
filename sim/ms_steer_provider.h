/* ms_steer_provider.h - where a maneuver gets its wheel angles from.
 *
 * A maneuver never calls the steering core directly: it calls a provider with
 * the steering input (demand + speed) once per steering period and holds the
 * returned angles (zero-order hold) until the next call.  In-process, the
 * provider wraps ms_steer_step (below); the CAN plant sends the demand and
 * speed frames and waits for the wheel-command frames.
 */
#ifndef MS_STEER_PROVIDER_H
#define MS_STEER_PROVIDER_H

#include <stdint.h>

#include "ms_steer.h"

/* Returns 0 and fills *out, or non-zero when no command could be obtained
 * (the maneuver then stops with MS_TURN_E_PROVIDER / its own error). */
typedef int (*ms_steer_provider)(void *ctx, const ms_steer_input *in, uint32_t now_us,
                                 ms_steer_output *out);

/* In-process provider: ctx is an initialised ms_steer; calls ms_steer_step. */
int ms_steer_provider_core(void *ctx, const ms_steer_input *in, uint32_t now_us, ms_steer_output *out);

/* The steering core's parameters for an in-process maneuver steered every
 * period_us: the defaults with step_us = period_us and the demand/speed
 * freshness timeouts raised to at least 5 periods (a long steering period
 * must not trip the core's supervision). */
ms_steer_params ms_steer_provider_params(uint32_t period_us);

/* The same from base instead of the defaults (NULL: the defaults): its steering
 * strategy, speed limit and timeouts, step_us = period_us, the timeouts raised
 * as above. */
ms_steer_params ms_steer_provider_params_from(const ms_steer_params *base, uint32_t period_us);

#endif
