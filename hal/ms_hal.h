/* ms_hal.h - the hardware abstraction layer: the only interface to clocks and CAN.
 *
 * A platform is a `const ms_hal_ops` table plus a context pointer (libcanard /
 * Zephyr style).  Operations marked mandatory must be non-NULL; an optional
 * operation may be NULL, and the wrappers below then return MS_HAL_ENOTSUP.
 * Every function returns an ms_hal_status; results come back through out
 * parameters, never as in-band sentinel values.  Failures that are not the
 * caller's business at the moment (dropped frames, bus-off, retries) are
 * counted in ms_hal_errors rather than reported through errno.
 *
 * Implementations: hal/linux/ (SocketCAN + CLOCK_MONOTONIC), hal/mem/
 * (in-memory bus for tests), hal/bxcan/ (STM32F4 bxCAN controller, ECU).
 */
#ifndef MS_HAL_H
#define MS_HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_can_frame.h"

typedef enum {
    MS_HAL_OK = 0,
    MS_HAL_EMPTY = 1,      /* can_recv: nothing pending (not an error) */
    MS_HAL_ENOTSUP = -1,   /* optional operation not provided by this platform */
    MS_HAL_EINVAL = -2,    /* bad argument (length > 8, id out of range, NULL) */
    MS_HAL_EBUSY = -3,     /* can_send: no TX buffer free after bounded retries */
    MS_HAL_EBUSOFF = -4,   /* controller is bus-off */
    MS_HAL_EIO = -5        /* any other platform failure */
} ms_hal_status;

/* Counters every CAN HAL keeps; all monotonically increasing, wrap at 2^32. */
typedef struct {
    uint32_t rx_frames;       /* data frames delivered by can_recv */
    uint32_t tx_frames;       /* data frames accepted by can_send */
    uint32_t rx_overflow;     /* frames lost because a receive queue was full */
    uint32_t tx_retries;      /* transient TX failures retried (e.g. ENOBUFS) */
    uint32_t tx_dropped;      /* frames given up after the retry bound */
    uint32_t tx_timeout;      /* controller-reported TX timeouts */
    uint32_t error_warning;   /* transitions to error-warning */
    uint32_t error_passive;   /* transitions to error-passive */
    uint32_t bus_off;         /* transitions to bus-off */
    uint32_t error_frames;    /* error frames seen of any class */
    uint8_t tec, rec;         /* last known transmit / receive error counters */
} ms_hal_errors;

/* The CAN controller's fault-confinement state (ISO 11898-1). */
typedef enum {
    MS_CAN_ERROR_ACTIVE = 0,  /* both error counters below 96 */
    MS_CAN_ERROR_WARNING,     /* a counter at 96 or above */
    MS_CAN_ERROR_PASSIVE,     /* a counter at 128 or above */
    MS_CAN_BUS_OFF            /* TEC beyond 255: off the bus until recovery */
} ms_can_state;

/* Static lower-case name of a state ("error_active", ..., "bus_off"). */
static inline const char *ms_can_state_name(ms_can_state s)
{
    switch (s) {
    case MS_CAN_ERROR_ACTIVE: return "error_active";
    case MS_CAN_ERROR_WARNING: return "error_warning";
    case MS_CAN_ERROR_PASSIVE: return "error_passive";
    case MS_CAN_BUS_OFF: return "bus_off";
    }
    return "unknown";
}

typedef struct ms_hal_ops {
    /* Mandatory: monotonic time in microseconds since an arbitrary epoch. */
    ms_hal_status (*now_us)(void *ctx, uint64_t *out_us);
    /* Mandatory: queue one frame for transmission; never blocks unboundedly. */
    ms_hal_status (*can_send)(void *ctx, const ms_can_frame *frame);
    /* Mandatory: take one received frame; MS_HAL_EMPTY when none is pending. */
    ms_hal_status (*can_recv)(void *ctx, ms_can_frame *frame);
    /* Optional: accept only these exact standard identifiers (n = 0: accept all). */
    ms_hal_status (*can_set_filters)(void *ctx, const uint32_t *ids, size_t n);
    /* Optional: copy the error counters. */
    ms_hal_status (*can_get_errors)(void *ctx, ms_hal_errors *out);
    /* Optional: sleep until the absolute monotonic time t_us. */
    ms_hal_status (*sleep_until_us)(void *ctx, uint64_t t_us);
    /* Optional: wait until a frame can be received or the monotonic time
     * deadline_us has come; *readable says which.  A signal may end the wait
     * early (MS_HAL_OK, *readable false). */
    ms_hal_status (*can_wait)(void *ctx, uint64_t deadline_us, bool *readable);
    /* Optional: the controller's fault-confinement state now. */
    ms_hal_status (*can_state)(void *ctx, ms_can_state *out);
} ms_hal_ops;

typedef struct {
    const ms_hal_ops *ops;
    void *ctx;
} ms_hal;

/* Read the monotonic clock. */
static inline ms_hal_status ms_hal_now_us(const ms_hal *h, uint64_t *out_us)
{
    return h->ops->now_us(h->ctx, out_us);
}

/* Send one frame. */
static inline ms_hal_status ms_hal_can_send(const ms_hal *h, const ms_can_frame *f)
{
    return h->ops->can_send(h->ctx, f);
}

/* Receive one frame, or MS_HAL_EMPTY. */
static inline ms_hal_status ms_hal_can_recv(const ms_hal *h, ms_can_frame *f)
{
    return h->ops->can_recv(h->ctx, f);
}

/* Install exact-ID receive filters, or MS_HAL_ENOTSUP. */
static inline ms_hal_status ms_hal_can_set_filters(const ms_hal *h, const uint32_t *ids, size_t n)
{
    return h->ops->can_set_filters ? h->ops->can_set_filters(h->ctx, ids, n) : MS_HAL_ENOTSUP;
}

/* Copy the error counters, or MS_HAL_ENOTSUP. */
static inline ms_hal_status ms_hal_can_get_errors(const ms_hal *h, ms_hal_errors *out)
{
    return h->ops->can_get_errors ? h->ops->can_get_errors(h->ctx, out) : MS_HAL_ENOTSUP;
}

/* Sleep until an absolute monotonic time, or MS_HAL_ENOTSUP. */
static inline ms_hal_status ms_hal_sleep_until_us(const ms_hal *h, uint64_t t_us)
{
    return h->ops->sleep_until_us ? h->ops->sleep_until_us(h->ctx, t_us) : MS_HAL_ENOTSUP;
}

/* Wait for a receivable frame or the deadline (*readable says which), or MS_HAL_ENOTSUP. */
static inline ms_hal_status ms_hal_can_wait(const ms_hal *h, uint64_t deadline_us, bool *readable)
{
    *readable = false;
    return h->ops->can_wait ? h->ops->can_wait(h->ctx, deadline_us, readable) : MS_HAL_ENOTSUP;
}

/* The controller's fault-confinement state, or MS_HAL_ENOTSUP. */
static inline ms_hal_status ms_hal_can_state(const ms_hal *h, ms_can_state *out)
{
    return h->ops->can_state ? h->ops->can_state(h->ctx, out) : MS_HAL_ENOTSUP;
}

#endif
