/* ms_hal_mem.c - in-memory CAN bus (see ms_hal_mem.h). */
#include "ms_hal_mem.h"

static ms_hal_status mem_now(void *ctx, uint64_t *out_us);
static ms_hal_status mem_send(void *ctx, const ms_can_frame *f);
static ms_hal_status mem_recv(void *ctx, ms_can_frame *f);
static ms_hal_status mem_filters(void *ctx, const uint32_t *ids, size_t n);
static ms_hal_status mem_errors(void *ctx, ms_hal_errors *out);
static ms_hal_status mem_sleep(void *ctx, uint64_t t_us);
static ms_hal_status mem_wait(void *ctx, uint64_t deadline_us, bool *readable);
static ms_hal_status mem_state(void *ctx, ms_can_state *out);

/* mandatory operations, then every optional one */
static const ms_hal_ops mem_ops = {
    .now_us = mem_now, .can_send = mem_send, .can_recv = mem_recv,
    .can_set_filters = mem_filters, .can_get_errors = mem_errors, .sleep_until_us = mem_sleep,
    .can_wait = mem_wait, .can_state = mem_state,
};

void ms_mem_bus_init(ms_mem_bus *bus)
{
    *bus = (ms_mem_bus){0};
}

ms_hal_status ms_mem_bus_add_node(ms_mem_bus *bus, ms_hal *hal, unsigned *index)
{
    if (!bus || !hal)
        return MS_HAL_EINVAL;
    if (bus->n_nodes >= MS_MEM_MAX_NODES)
        return MS_HAL_EBUSY;
    ms_mem_node *n = &bus->node[bus->n_nodes];
    *n = (ms_mem_node){0};
    n->bus = bus;
    n->index = bus->n_nodes;
    n->attached = true;
    hal->ops = &mem_ops;
    hal->ctx = n;
    if (index)
        *index = bus->n_nodes;
    bus->n_nodes++;
    return MS_HAL_OK;
}

void ms_mem_bus_set_fault_hook(ms_mem_bus *bus, ms_mem_fault_fn fn, void *user)
{
    bus->fault = fn;
    bus->fault_user = user;
}

void ms_mem_bus_set_clock(ms_mem_bus *bus, ms_hal_status (*now_fn)(void *, uint64_t *),
                          ms_hal_status (*sleep_fn)(void *, uint64_t), void *ctx)
{
    bus->ext_now = now_fn;
    bus->ext_sleep = sleep_fn;
    bus->ext_ctx = ctx;
}

static bool filter_accepts(const ms_mem_node *n, const ms_can_frame *f)
{
    if (n->n_filters == 0)
        return true;
    if (f->flags & (MS_CAN_FLAG_EXTENDED | MS_CAN_FLAG_RTR))
        return false;  /* exact standard-ID filters, as the SocketCAN HAL installs them */
    for (size_t i = 0; i < n->n_filters; i++)
        if (n->filters[i] == f->id)
            return true;
    return false;
}

static uint64_t bus_time(ms_mem_bus *bus)
{
    uint64_t t = bus->now_us;
    if (bus->ext_now && bus->ext_now(bus->ext_ctx, &t) != MS_HAL_OK)
        t = bus->now_us;
    return t;
}

static void enqueue(ms_mem_node *n, const ms_can_frame *f, uint64_t t)
{
    if (n->bus_off || !filter_accepts(n, f))
        return;
    if (n->count == MS_MEM_QUEUE_LEN) {
        n->err.rx_overflow++;
        return;
    }
    ms_can_frame *slot = &n->q[(n->head + n->count) % MS_MEM_QUEUE_LEN];
    *slot = *f;
    slot->timestamp_us = t;
    n->count++;
}

/* Deliver delayed frames that are due, earliest first (send order on ties). */
static void release_due(ms_mem_bus *bus)
{
    uint64_t t = bus_time(bus);
    for (unsigned round = 0; round < MS_MEM_MAX_DELAYED; round++) {
        ms_mem_delayed *best = NULL;
        for (unsigned i = 0; i < MS_MEM_MAX_DELAYED; i++) {
            ms_mem_delayed *d = &bus->delayed[i];
            if (d->used && d->at_us <= t &&
                (!best || d->at_us < best->at_us || (d->at_us == best->at_us && d->order < best->order)))
                best = d;
        }
        if (!best)
            return;
        best->used = false;
        enqueue(&bus->node[best->to], &best->f, t);
    }
}

void ms_mem_bus_advance(ms_mem_bus *bus, uint64_t dt_us)
{
    bus->now_us += dt_us;
    release_due(bus);
}

void ms_mem_bus_set_time(ms_mem_bus *bus, uint64_t t_us)
{
    if (t_us > bus->now_us)
        bus->now_us = t_us;
    release_due(bus);
}

void ms_mem_bus_inject_error(ms_mem_bus *bus, unsigned index, ms_mem_error e)
{
    if (index >= bus->n_nodes)
        return;
    ms_mem_node *n = &bus->node[index];
    n->err.error_frames++;
    switch (e) {
    case MS_MEM_ERR_WARNING:
        n->err.error_warning++;
        n->err.tec = 96;
        n->state = MS_CAN_ERROR_WARNING;
        break;
    case MS_MEM_ERR_PASSIVE:
        n->err.error_passive++;
        n->err.tec = 128;
        n->state = MS_CAN_ERROR_PASSIVE;
        break;
    case MS_MEM_ERR_BUS_OFF:
        n->err.bus_off++;
        n->err.tec = 255;
        n->bus_off = true;
        n->state = MS_CAN_BUS_OFF;
        break;
    case MS_MEM_ERR_TX_TIMEOUT:
        n->err.tx_timeout++;
        break;
    case MS_MEM_ERR_RESTART:
        n->bus_off = false;
        n->err.tec = 0;
        n->err.rec = 0;
        n->state = MS_CAN_ERROR_ACTIVE;
        break;
    }
}

unsigned ms_mem_bus_pending(const ms_mem_bus *bus, unsigned index)
{
    return index < bus->n_nodes ? bus->node[index].count : 0u;
}

static ms_hal_status mem_now(void *ctx, uint64_t *out_us)
{
    ms_mem_node *n = ctx;
    if (!out_us)
        return MS_HAL_EINVAL;
    *out_us = bus_time(n->bus);
    return MS_HAL_OK;
}

static ms_hal_status mem_sleep(void *ctx, uint64_t t_us)
{
    ms_mem_node *n = ctx;
    ms_mem_bus *bus = n->bus;
    if (bus->ext_sleep) {
        ms_hal_status st = bus->ext_sleep(bus->ext_ctx, t_us);
        release_due(bus);
        return st;
    }
    ms_mem_bus_set_time(bus, t_us);
    return MS_HAL_OK;
}

/* Frames only arrive from other nodes' sends (single-threaded) or from the
 * delay list: when none is queued, sleep to the deadline (which releases the
 * delayed frames due by then) and look again. */
static ms_hal_status mem_wait(void *ctx, uint64_t deadline_us, bool *readable)
{
    ms_mem_node *n = ctx;
    if (!readable)
        return MS_HAL_EINVAL;
    *readable = n->count > 0;
    if (*readable || bus_time(n->bus) >= deadline_us)
        return MS_HAL_OK;
    const ms_hal_status st = mem_sleep(ctx, deadline_us);
    *readable = n->count > 0;
    return st;
}

static ms_hal_status mem_state(void *ctx, ms_can_state *out)
{
    const ms_mem_node *n = ctx;
    if (!out)
        return MS_HAL_EINVAL;
    *out = n->state;
    return MS_HAL_OK;
}

static ms_hal_status mem_send(void *ctx, const ms_can_frame *f)
{
    ms_mem_node *n = ctx;
    ms_mem_bus *bus = n->bus;
    if (!f || f->len > MS_CAN_MAX_DLC || (f->flags & MS_CAN_FLAG_ERROR) ||
        f->id > ((f->flags & MS_CAN_FLAG_EXTENDED) ? 0x1FFFFFFFu : 0x7FFu))
        return MS_HAL_EINVAL;
    if (n->bus_off)
        return MS_HAL_EBUSOFF;
    uint64_t t = bus_time(bus);
    n->err.tx_frames++;
    for (unsigned i = 0; i < bus->n_nodes; i++) {
        if (i == n->index)
            continue;
        ms_can_frame copy = *f;
        uint32_t delay = 0;
        ms_mem_action a = bus->fault ? bus->fault(bus->fault_user, n->index, i, &copy, &delay) : MS_MEM_PASS;
        if (a == MS_MEM_DROP)
            continue;
        if (a == MS_MEM_DELAY && delay > 0) {
            unsigned k = 0;
            while (k < MS_MEM_MAX_DELAYED && bus->delayed[k].used)
                k++;
            if (k == MS_MEM_MAX_DELAYED) {
                bus->delay_overflow++;
                continue;
            }
            bus->delayed[k] = (ms_mem_delayed){ copy, i, t + delay, bus->delay_order++, true };
            continue;
        }
        enqueue(&bus->node[i], &copy, t);
    }
    return MS_HAL_OK;
}

static ms_hal_status mem_recv(void *ctx, ms_can_frame *f)
{
    ms_mem_node *n = ctx;
    if (!f)
        return MS_HAL_EINVAL;
    release_due(n->bus);
    if (n->count == 0)
        return MS_HAL_EMPTY;
    *f = n->q[n->head];
    n->head = (n->head + 1u) % MS_MEM_QUEUE_LEN;
    n->count--;
    n->err.rx_frames++;
    return MS_HAL_OK;
}

static ms_hal_status mem_filters(void *ctx, const uint32_t *ids, size_t count)
{
    ms_mem_node *n = ctx;
    if (count > MS_MEM_MAX_FILTERS || (count > 0 && !ids))
        return MS_HAL_EINVAL;
    for (size_t i = 0; i < count; i++)
        if (ids[i] > 0x7FFu)
            return MS_HAL_EINVAL;
    for (size_t i = 0; i < count; i++)
        n->filters[i] = ids[i];
    n->n_filters = count;
    return MS_HAL_OK;
}

static ms_hal_status mem_errors(void *ctx, ms_hal_errors *out)
{
    const ms_mem_node *n = ctx;
    if (!out)
        return MS_HAL_EINVAL;
    *out = n->err;
    return MS_HAL_OK;
}

ms_mem_action ms_mem_simple_fault_hook(void *user, unsigned from, unsigned to, ms_can_frame *f,
                                       uint32_t *delay_us)
{
    (void)from;
    (void)to;
    ms_mem_simple_faults *p = user;
    if (p->id != 0xFFFFFFFFu && f->id != p->id)
        return MS_MEM_PASS;
    uint32_t k = p->seen++;
    if (k < p->skip)
        return MS_MEM_PASS;
    k -= p->skip;
    if (k < p->drop) {
        p->dropped++;
        return MS_MEM_DROP;
    }
    k -= p->drop;
    if (k < p->corrupt) {
        if (p->corrupt_byte < MS_CAN_MAX_DLC)
            f->data[p->corrupt_byte] = (uint8_t)(f->data[p->corrupt_byte] ^ p->corrupt_mask);
        p->corrupted++;
        return MS_MEM_PASS;
    }
    k -= p->corrupt;
    if (k < p->delay) {
        *delay_us = p->delay_us;
        p->delayed++;
        return MS_MEM_DELAY;
    }
    return MS_MEM_PASS;
}
