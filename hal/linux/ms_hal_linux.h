/* ms_hal_linux.h - the Linux HAL: SocketCAN raw socket + CLOCK_MONOTONIC.
 *
 * One ms_linux_can per interface (caller-owned).  The socket is non-blocking,
 * bound to one interface, with exact standard-ID filters (can_set_filters),
 * error frames enabled (bus-off, TX timeout, controller warning/passive,
 * protocol errors, restarts: counted in ms_hal_errors, never returned as data),
 * kernel RX timestamps (SO_TIMESTAMPNS, converted to the monotonic clock) and
 * the kernel's drop counter (SO_RXQ_OVFL -> rx_overflow).  can_send retries a
 * full TX queue (ENOBUFS/EAGAIN) a bounded number of times, then drops.
 */
#ifndef MS_HAL_LINUX_H
#define MS_HAL_LINUX_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_hal.h"

#define MS_LINUX_IFNAME_MAX 16   /* IFNAMSIZ */

typedef struct {
    int fd;                      /* -1 when closed */
    char ifname[MS_LINUX_IFNAME_MAX];
    int last_errno;              /* errno of the last failed system call */
    const char *last_call;       /* which call failed (static string) */
    unsigned tx_retry_max;       /* retries of a full TX queue (default 3) */
    unsigned tx_retry_wait_us;   /* pause between them (default 100 us) */
    bool bus_off;                /* between a bus-off and a restart error frame */
    ms_can_state state;          /* from the controller error frames (warning, passive, bus-off, restart) */
    uint32_t kernel_drops;       /* last SO_RXQ_OVFL value */
    ms_hal_errors err;
} ms_linux_can;

/* Open and bind a raw CAN socket on ifname.  On failure returns MS_HAL_EIO
 * (MS_HAL_ENOTSUP when the kernel has no SocketCAN: EAFNOSUPPORT) with
 * c->last_errno and c->last_call set, and c->fd = -1. */
ms_hal_status ms_linux_can_open(ms_linux_can *c, const char *ifname);

/* Close the socket (idempotent). */
void ms_linux_can_close(ms_linux_can *c);

/* The ops table bound to c (every optional op provided). */
ms_hal ms_linux_hal(ms_linux_can *c);

/* Wait until a frame is readable or the monotonic time deadline_us passes;
 * *readable tells which.  A signal ends the wait early (MS_HAL_OK, not readable). */
ms_hal_status ms_linux_can_wait(ms_linux_can *c, uint64_t deadline_us, bool *readable);

/* CLOCK_MONOTONIC in microseconds (ctx unused: usable as a clock-only op). */
ms_hal_status ms_linux_clock_now(void *ctx, uint64_t *out_us);

/* clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) until t_us; a signal ends it early. */
ms_hal_status ms_linux_clock_sleep_until(void *ctx, uint64_t t_us);

#endif
