/* ecu_config.c - the production image's built-in configuration, see ecu_config.h. */
#include "ecu_config.h"

#include <stddef.h>

#ifndef ECU_AWS_STRATEGY
#define ECU_AWS_STRATEGY 0   /* the fade: ms_steer_params_default */
#endif
_Static_assert(ECU_AWS_STRATEGY >= 0 && ECU_AWS_STRATEGY < ECU_STRATEGY_COUNT,
               "ECU_AWS_STRATEGY: 0 fade, 1 phase, 2 locked (make ecu ECU_STRATEGY=...)");

const ms_steer_params *ecu_config_params_for(unsigned strategy)
{
    switch (strategy) {
    case ECU_STRATEGY_FADE: return &ms_steer_params_default;
    case ECU_STRATEGY_PHASE: return &ms_steer_params_phase;
    case ECU_STRATEGY_LOCKED: return &ms_steer_params_locked;
    default: return NULL;
    }
}

const ms_steer_cfg *ecu_config_steer(void) { return &ms_cfg_original; }

const ms_steer_params *ecu_config_params(void) { return ecu_config_params_for((unsigned)ECU_AWS_STRATEGY); }

const ms_node_cfg *ecu_config_node(void) { return &ms_node_cfg_default; }
