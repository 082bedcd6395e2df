/* ms_hal_linux.c - SocketCAN + CLOCK_MONOTONIC implementation of ms_hal.h. */
#define _GNU_SOURCE  /* ppoll, SOCK_NONBLOCK */
#include "ms_hal_linux.h"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#define MAX_FILTERS 64u
#define MAX_ERROR_FRAMES_PER_RECV 32u  /* bounds the work of one can_recv call */

static uint64_t ts_to_us(const struct timespec *ts)
{
    return (uint64_t)ts->tv_sec * 1000000u + (uint64_t)ts->tv_nsec / 1000u;
}

ms_hal_status ms_linux_clock_now(void *ctx, uint64_t *out_us)
{
    (void)ctx;
    struct timespec ts;
    if (!out_us)
        return MS_HAL_EINVAL;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return MS_HAL_EIO;
    *out_us = ts_to_us(&ts);
    return MS_HAL_OK;
}

ms_hal_status ms_linux_clock_sleep_until(void *ctx, uint64_t t_us)
{
    (void)ctx;
    struct timespec ts = { (time_t)(t_us / 1000000u), (long)(t_us % 1000000u) * 1000L };
    int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
    return (rc == 0 || rc == EINTR) ? MS_HAL_OK : MS_HAL_EIO;
}

static ms_hal_status fail(ms_linux_can *c, const char *call)
{
    c->last_errno = errno;
    c->last_call = call;
    if (c->fd >= 0)
        close(c->fd);
    c->fd = -1;
    return c->last_errno == EAFNOSUPPORT || c->last_errno == EPROTONOSUPPORT ? MS_HAL_ENOTSUP : MS_HAL_EIO;
}

ms_hal_status ms_linux_can_open(ms_linux_can *c, const char *ifname)
{
    if (!c)
        return MS_HAL_EINVAL;
    memset(c, 0, sizeof *c);
    c->fd = -1;
    c->tx_retry_max = 3;
    c->tx_retry_wait_us = 100;
    if (!ifname || strlen(ifname) >= MS_LINUX_IFNAME_MAX) {
        c->last_errno = EINVAL;
        c->last_call = "interface name";
        return MS_HAL_EINVAL;
    }
    strcpy(c->ifname, ifname);
    c->fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (c->fd < 0)
        return fail(c, "socket(AF_CAN, SOCK_RAW, CAN_RAW)");
    unsigned idx = if_nametoindex(ifname);
    if (idx == 0)
        return fail(c, "if_nametoindex");
    can_err_mask_t emask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED |
                           CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_BUSERROR | CAN_ERR_TRX;
    if (setsockopt(c->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &emask, sizeof emask) != 0)
        return fail(c, "setsockopt(CAN_RAW_ERR_FILTER)");
    int one = 1;
    if (setsockopt(c->fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0)
        return fail(c, "setsockopt(SO_TIMESTAMPNS)");
    if (setsockopt(c->fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0)
        return fail(c, "setsockopt(SO_RXQ_OVFL)");
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(c->fd, (struct sockaddr *)&addr, sizeof addr) != 0)
        return fail(c, "bind");
    return MS_HAL_OK;
}

void ms_linux_can_close(ms_linux_can *c)
{
    if (c && c->fd >= 0) {
        close(c->fd);
        c->fd = -1;
    }
}

static void handle_error_frame(ms_linux_can *c, const struct can_frame *cf)
{
    canid_t cls = cf->can_id & CAN_ERR_MASK;
    c->err.error_frames++;
    if (cls & CAN_ERR_TX_TIMEOUT)
        c->err.tx_timeout++;
    if (cls & CAN_ERR_CRTL) {
        uint8_t s = cf->data[1];
        if (s & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
            c->err.error_warning++;
            if (c->state < MS_CAN_ERROR_WARNING)
                c->state = MS_CAN_ERROR_WARNING;
        }
        if (s & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
            c->err.error_passive++;
            if (c->state < MS_CAN_ERROR_PASSIVE)
                c->state = MS_CAN_ERROR_PASSIVE;
        }
#ifdef CAN_ERR_CRTL_ACTIVE
        if (s & CAN_ERR_CRTL_ACTIVE)
            c->state = MS_CAN_ERROR_ACTIVE;
#endif
        if (s & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW))
            c->err.rx_overflow++;
    }
    if (cls & CAN_ERR_BUSOFF) {
        c->err.bus_off++;
        c->bus_off = true;
        c->state = MS_CAN_BUS_OFF;
    }
    if (cls & CAN_ERR_RESTARTED) {
        c->bus_off = false;
        c->state = MS_CAN_ERROR_ACTIVE;
    }
#ifdef CAN_ERR_CNT
    if (cls & CAN_ERR_CNT) {
        c->err.tec = cf->data[6];
        c->err.rec = cf->data[7];
    }
#endif
}

static ms_hal_status lx_now(void *ctx, uint64_t *out_us)
{
    return ms_linux_clock_now(ctx, out_us);
}

static ms_hal_status lx_sleep(void *ctx, uint64_t t_us)
{
    return ms_linux_clock_sleep_until(ctx, t_us);
}

static ms_hal_status lx_send(void *ctx, const ms_can_frame *f)
{
    ms_linux_can *c = ctx;
    if (!f || f->len > MS_CAN_MAX_DLC || (f->flags & MS_CAN_FLAG_ERROR))
        return MS_HAL_EINVAL;
    bool ext = (f->flags & MS_CAN_FLAG_EXTENDED) != 0;
    if (f->id > (ext ? CAN_EFF_MASK : CAN_SFF_MASK))
        return MS_HAL_EINVAL;
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id | (ext ? CAN_EFF_FLAG : 0u) | ((f->flags & MS_CAN_FLAG_RTR) ? CAN_RTR_FLAG : 0u);
    cf.can_dlc = f->len;
    memcpy(cf.data, f->data, f->len);
    for (unsigned attempt = 0;; attempt++) {
        ssize_t n = write(c->fd, &cf, sizeof cf);
        if (n == (ssize_t)sizeof cf) {
            c->err.tx_frames++;
            return MS_HAL_OK;
        }
        if (n >= 0) {
            c->last_errno = EIO;
            c->last_call = "write (short)";
            return MS_HAL_EIO;
        }
        c->last_errno = errno;
        c->last_call = "write";
        if (errno == EINTR)
            continue;  /* a signal is not a TX failure; bounded by the signal rate */
        if (errno != ENOBUFS && errno != EAGAIN)
            return c->bus_off || errno == ENETDOWN ? MS_HAL_EBUSOFF : MS_HAL_EIO;
        if (attempt >= c->tx_retry_max) {
            c->err.tx_dropped++;
            return MS_HAL_EBUSY;
        }
        /* The interface queue is full (a busy or absent bus): give the
         * controller a moment, a bounded number of times. */
        c->err.tx_retries++;
        struct timespec ts = { 0, (long)c->tx_retry_wait_us * 1000L };
        nanosleep(&ts, NULL);
    }
}

static ms_hal_status lx_recv(void *ctx, ms_can_frame *f)
{
    ms_linux_can *c = ctx;
    if (!f)
        return MS_HAL_EINVAL;
    for (unsigned k = 0; k <= MAX_ERROR_FRAMES_PER_RECV; k++) {
        struct can_frame cf;
        union {
            char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
            struct cmsghdr align;
        } ctrl;
        struct iovec iov = { &cf, sizeof cf };
        struct msghdr msg;
        memset(&msg, 0, sizeof msg);
        msg.msg_iov = &iov;
        msg.msg_iovlen = 1;
        msg.msg_control = ctrl.buf;
        msg.msg_controllen = sizeof ctrl.buf;
        ssize_t n = recvmsg(c->fd, &msg, MSG_DONTWAIT);
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)
                return MS_HAL_EMPTY;
            c->last_errno = errno;
            c->last_call = "recvmsg";
            return c->bus_off || errno == ENETDOWN ? MS_HAL_EBUSOFF : MS_HAL_EIO;
        }
        if (n != (ssize_t)sizeof cf)
            continue;  /* not a classic CAN frame (CAN FD is not enabled on the socket) */
        uint64_t ts_us = 0;
        for (struct cmsghdr *cm = CMSG_FIRSTHDR(&msg); cm; cm = CMSG_NXTHDR(&msg, cm)) {
            if (cm->cmsg_level != SOL_SOCKET)
                continue;
            if (cm->cmsg_type == SO_TIMESTAMPNS) {
                struct timespec kts;
                memcpy(&kts, CMSG_DATA(cm), sizeof kts);
                /* The kernel stamps CLOCK_REALTIME; move it onto the monotonic
                 * clock through the current offset between the two. */
                struct timespec rt, mt;
                if (clock_gettime(CLOCK_REALTIME, &rt) == 0 && clock_gettime(CLOCK_MONOTONIC, &mt) == 0) {
                    int64_t off = (int64_t)ts_to_us(&rt) - (int64_t)ts_to_us(&mt);
                    int64_t t = (int64_t)ts_to_us(&kts) - off;
                    int64_t now = (int64_t)ts_to_us(&mt);
                    ts_us = (uint64_t)(t > now ? now : (t > 0 ? t : 0));
                }
            } else if (cm->cmsg_type == SO_RXQ_OVFL) {
                uint32_t drops;
                memcpy(&drops, CMSG_DATA(cm), sizeof drops);
                c->err.rx_overflow += drops - c->kernel_drops;
                c->kernel_drops = drops;
            }
        }
        if (cf.can_id & CAN_ERR_FLAG) {
            handle_error_frame(c, &cf);
            continue;
        }
        if (ts_us == 0 && ms_linux_clock_now(NULL, &ts_us) != MS_HAL_OK)
            ts_us = 0;
        memset(f, 0, sizeof *f);
        bool ext = (cf.can_id & CAN_EFF_FLAG) != 0;
        f->id = cf.can_id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK);
        f->flags = (uint8_t)((ext ? MS_CAN_FLAG_EXTENDED : 0u) | ((cf.can_id & CAN_RTR_FLAG) ? MS_CAN_FLAG_RTR : 0u));
        f->len = cf.can_dlc > MS_CAN_MAX_DLC ? (uint8_t)MS_CAN_MAX_DLC : cf.can_dlc;
        memcpy(f->data, cf.data, f->len);
        f->timestamp_us = ts_us;
        c->err.rx_frames++;
        return MS_HAL_OK;
    }
    return MS_HAL_EMPTY;  /* only error frames so far; the caller polls again next cycle */
}

static ms_hal_status lx_filters(void *ctx, const uint32_t *ids, size_t count)
{
    ms_linux_can *c = ctx;
    struct can_filter flt[MAX_FILTERS];
    if (count > MAX_FILTERS || (count > 0 && !ids))
        return MS_HAL_EINVAL;
    for (size_t i = 0; i < count; i++) {
        if (ids[i] > CAN_SFF_MASK)
            return MS_HAL_EINVAL;
        flt[i].can_id = ids[i];
        /* exact match: all 11 ID bits, and reject extended and RTR frames */
        flt[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (count == 0) {
        flt[0].can_id = 0;
        flt[0].can_mask = 0;  /* match everything */
        count = 1;
    }
    if (setsockopt(c->fd, SOL_CAN_RAW, CAN_RAW_FILTER, flt, (socklen_t)(count * sizeof flt[0])) != 0) {
        c->last_errno = errno;
        c->last_call = "setsockopt(CAN_RAW_FILTER)";
        return MS_HAL_EIO;
    }
    return MS_HAL_OK;
}

static ms_hal_status lx_errors(void *ctx, ms_hal_errors *out)
{
    const ms_linux_can *c = ctx;
    if (!out)
        return MS_HAL_EINVAL;
    *out = c->err;
    return MS_HAL_OK;
}

static ms_hal_status lx_wait(void *ctx, uint64_t deadline_us, bool *readable)
{
    return ms_linux_can_wait(ctx, deadline_us, readable);
}

static ms_hal_status lx_state(void *ctx, ms_can_state *out)
{
    const ms_linux_can *c = ctx;
    if (!out)
        return MS_HAL_EINVAL;
    *out = c->state;
    return MS_HAL_OK;
}

/* mandatory operations, then every optional one */
static const ms_hal_ops linux_ops = {
    .now_us = lx_now, .can_send = lx_send, .can_recv = lx_recv,
    .can_set_filters = lx_filters, .can_get_errors = lx_errors, .sleep_until_us = lx_sleep,
    .can_wait = lx_wait, .can_state = lx_state,
};

ms_hal ms_linux_hal(ms_linux_can *c)
{
    ms_hal h = { &linux_ops, c };
    return h;
}

ms_hal_status ms_linux_can_wait(ms_linux_can *c, uint64_t deadline_us, bool *readable)
{
    uint64_t now;
    *readable = false;
    if (ms_linux_clock_now(NULL, &now) != MS_HAL_OK)
        return MS_HAL_EIO;
    uint64_t dt = deadline_us > now ? deadline_us - now : 0;
    struct timespec ts = { (time_t)(dt / 1000000u), (long)(dt % 1000000u) * 1000L };
    struct pollfd p = { c->fd, POLLIN, 0 };
    int rc = ppoll(&p, 1, &ts, NULL);
    if (rc < 0) {
        if (errno == EINTR)
            return MS_HAL_OK;
        c->last_errno = errno;
        c->last_call = "ppoll";
        return MS_HAL_EIO;
    }
    *readable = rc > 0 && (p.revents & POLLIN);
    return MS_HAL_OK;
}
