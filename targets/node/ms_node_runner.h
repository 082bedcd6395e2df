/* ms_node_runner.h - the steering node over a HAL: one loop for steerd and the ECU image.
 *
 * What a node period is on any platform: frames from the HAL into the node
 * (ms_node_rx, each at its receive time), one ms_node_step, its frames out
 * through the HAL, and what the HAL reports back (refused frames, new
 * error-passive / bus-off / TX-timeout events, the controller state) noted
 * to the node for its status frame.  The caller decides when a period runs
 * (a fixed period on an absolute deadline, one period per demand frame in
 * lockstep, the ECU's SysTick) and when one overran.
 *
 * Board-independent C over ms_hal (hal/ms_hal.h), integer only, no
 * allocation, no I/O: built for the host (steerd, tests) and the Cortex-M
 * images alike.
 */
#ifndef MS_NODE_RUNNER_H
#define MS_NODE_RUNNER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_hal.h"
#include "ms_node.h"

typedef struct {
    ms_node node;
    uint32_t bus_events;          /* error_passive + bus_off + tx_timeout last seen */
    uint64_t tx_failed;           /* frames the HAL refused (also noted to the node) */
    uint64_t tx_sent;             /* frames the HAL took */
    uint64_t rx_handled;          /* frames handed to ms_node_rx */
    bool have_can_state;          /* the HAL reports its controller state */
    ms_can_state can_state;       /* at the last step */
} ms_node_runner;

/* What one ms_node_runner_receive took. */
typedef struct {
    size_t taken;                 /* frames handed to the node */
    bool demand;                  /* it stopped at a demand-ID frame (stop_at_demand) */
    uint64_t demand_rx_us;        /* that frame's receive time */
} ms_node_runner_rx;

/* Initialise the node (ms_node_init) and the counters. */
ms_node_init_result ms_node_runner_init(ms_node_runner *r, const ms_steer_cfg *cfg, const ms_steer_params *par,
                                        const ms_node_cfg *ncfg);

/* The receive time of frame f taken at now_us: its HAL time stamp, or now_us
 * when it has none (0) or one after now_us (a kernel time stamp converted
 * from another clock can land a few microseconds late). */
static inline uint64_t ms_node_runner_rx_time(const ms_can_frame *f, uint64_t now_us)
{
    return (f->timestamp_us == 0u || f->timestamp_us > now_us) ? now_us : f->timestamp_us;
}

/* Up to max_rx received frames into the node, each at its receive time;
 * with stop_at_demand, stop after the first demand-ID frame (used or not:
 * lockstep gives each one step).  Stops early when the HAL has nothing. */
ms_node_runner_rx ms_node_runner_receive(ms_node_runner *r, const ms_hal *hal, uint64_t now_us, size_t max_rx,
                                         bool stop_at_demand);

/* Called for every frame the HAL took in ms_node_runner_step (may be NULL). */
typedef void (*ms_node_runner_sent_fn)(void *ctx, const ms_can_frame *f);

/* One ms_node_step at now_us (the node's 32-bit clock is its low word), its
 * frames to the HAL (refused ones noted as TX failures), new bus error events
 * noted, the controller state read.  hal == NULL: no CAN (the node still
 * steps; every frame counts as refused).  Returns the frames produced. */
size_t ms_node_runner_step(ms_node_runner *r, const ms_hal *hal, uint64_t now_us, ms_node_runner_sent_fn sent,
                           void *sent_ctx);

#endif
