/* ms_hal_mem.h - an in-memory CAN bus implementing hal/ms_hal.h, for tests.
 *
 * Several nodes share one bus (caller-owned ms_mem_bus, no allocation).  A
 * frame sent by one node is delivered to every other node whose exact-ID
 * filter accepts it (like SocketCAN, the sender does not hear itself), in send
 * order, into that node's bounded receive queue (full: counted as rx_overflow).
 * Time is simulated: the bus clock only moves through ms_mem_bus_advance(),
 * ms_mem_bus_set_time() or a node's sleep_until_us (which jumps the clock to
 * the wake-up time), unless an external clock is installed.  Every optional
 * op of ms_hal_ops is implemented.
 *
 * Fault injection: a hook sees each (frame, receiver) pair and may drop it,
 * corrupt it (it gets a modifiable copy) or delay it; ms_mem_simple_faults is
 * a ready-made hook for the common cases.  Controller errors (bus-off,
 * error-passive, TX timeout) are injected per node.
 */
#ifndef MS_HAL_MEM_H
#define MS_HAL_MEM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_hal.h"

#define MS_MEM_MAX_NODES 8u
#define MS_MEM_QUEUE_LEN 64u
#define MS_MEM_MAX_FILTERS 32u
#define MS_MEM_MAX_DELAYED 64u

typedef enum {
    MS_MEM_PASS = 0,   /* deliver now (possibly modified) */
    MS_MEM_DROP,       /* the receiver never sees it */
    MS_MEM_DELAY       /* deliver when the bus clock reaches now + *delay_us */
} ms_mem_action;

/* Fault hook: called once per frame and receiving node; may modify *f. */
typedef ms_mem_action (*ms_mem_fault_fn)(void *user, unsigned from, unsigned to, ms_can_frame *f,
                                         uint32_t *delay_us);

/* Injectable controller events. */
typedef enum {
    MS_MEM_ERR_WARNING = 0,
    MS_MEM_ERR_PASSIVE,
    MS_MEM_ERR_BUS_OFF,    /* can_send returns MS_HAL_EBUSOFF and nothing is received until restart */
    MS_MEM_ERR_TX_TIMEOUT,
    MS_MEM_ERR_RESTART     /* leave bus-off */
} ms_mem_error;

struct ms_mem_bus;

typedef struct {
    struct ms_mem_bus *bus;
    unsigned index;
    bool attached;
    bool bus_off;
    ms_can_state state;        /* follows the injected controller events */
    ms_can_frame q[MS_MEM_QUEUE_LEN];
    unsigned head, count;
    uint32_t filters[MS_MEM_MAX_FILTERS];
    size_t n_filters;          /* 0: accept all */
    ms_hal_errors err;
} ms_mem_node;

typedef struct {
    ms_can_frame f;
    unsigned to;
    uint64_t at_us;
    uint32_t order;
    bool used;
} ms_mem_delayed;

typedef struct ms_mem_bus {
    uint64_t now_us;
    ms_mem_node node[MS_MEM_MAX_NODES];
    unsigned n_nodes;
    ms_mem_delayed delayed[MS_MEM_MAX_DELAYED];
    uint32_t delay_order;
    uint32_t delay_overflow;   /* delayed frames dropped because the delay list was full */
    ms_mem_fault_fn fault;
    void *fault_user;
    ms_hal_status (*ext_now)(void *ctx, uint64_t *out_us);
    ms_hal_status (*ext_sleep)(void *ctx, uint64_t t_us);
    void *ext_ctx;
} ms_mem_bus;

/* Empty bus at time 0, no nodes, no fault hook. */
void ms_mem_bus_init(ms_mem_bus *bus);

/* Add a node; *hal gets its ops table and context.  MS_HAL_EBUSY when full. */
ms_hal_status ms_mem_bus_add_node(ms_mem_bus *bus, ms_hal *hal, unsigned *index);

/* Install (or with fn = NULL remove) the fault hook. */
void ms_mem_bus_set_fault_hook(ms_mem_bus *bus, ms_mem_fault_fn fn, void *user);

/* Use another clock for now_us / sleep_until_us (e.g. the Linux HAL's); NULL: simulated. */
void ms_mem_bus_set_clock(ms_mem_bus *bus, ms_hal_status (*now_fn)(void *, uint64_t *),
                          ms_hal_status (*sleep_fn)(void *, uint64_t), void *ctx);

/* Advance the simulated clock by dt_us and release delayed frames that are due. */
void ms_mem_bus_advance(ms_mem_bus *bus, uint64_t dt_us);

/* Set the simulated clock (never backwards) and release delayed frames that are due. */
void ms_mem_bus_set_time(ms_mem_bus *bus, uint64_t t_us);

/* Inject a controller event at node index. */
void ms_mem_bus_inject_error(ms_mem_bus *bus, unsigned index, ms_mem_error e);

/* Frames waiting in node index's receive queue. */
unsigned ms_mem_bus_pending(const ms_mem_bus *bus, unsigned index);

/* A ready-made fault plan for ms_mem_simple_fault_hook (user = the plan). */
typedef struct {
    uint32_t id;               /* frames with this id only; 0xFFFFFFFF: every id */
    uint32_t skip;             /* let this many matching frames pass first */
    uint32_t drop;             /* then drop this many */
    uint32_t corrupt;          /* then corrupt this many (XOR corrupt_mask into byte corrupt_byte) */
    uint8_t corrupt_byte;
    uint8_t corrupt_mask;
    uint32_t delay;            /* then delay this many by delay_us */
    uint32_t delay_us;
    uint32_t seen, dropped, corrupted, delayed;  /* what happened */
} ms_mem_simple_faults;

/* Fault hook driven by an ms_mem_simple_faults plan. */
ms_mem_action ms_mem_simple_fault_hook(void *user, unsigned from, unsigned to, ms_can_frame *f,
                                       uint32_t *delay_us);

#endif
