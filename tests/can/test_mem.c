/* test_mem.c - the in-memory bus HAL: delivery, filters, queues, time, faults. */
#include "mem/ms_hal_mem.h"
#include "ms_test.h"

#include <string.h>

static ms_can_frame mk(uint32_t id, uint8_t b0)
{
    ms_can_frame f = { id, 2, 0, { b0, 0xAB }, 0 };
    return f;
}

static void test_delivery_not_to_self_in_order(void)
{
    ms_mem_bus bus;
    ms_mem_bus_init(&bus);
    ms_hal a, b, c;
    MS_CHECK_EQ_INT(ms_mem_bus_add_node(&bus, &a, NULL), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_mem_bus_add_node(&bus, &b, NULL), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_mem_bus_add_node(&bus, &c, NULL), MS_HAL_OK);
    ms_mem_bus_set_time(&bus, 1234);
    ms_can_frame f1 = mk(0x100, 1), f2 = mk(0x101, 2), r;
    MS_CHECK_EQ_INT(ms_hal_can_send(&a, &f1), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_hal_can_send(&a, &f2), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&a, &r), MS_HAL_EMPTY);
    for (int k = 0; k < 2; k++) {
        const ms_hal *h = k ? &c : &b;
        MS_CHECK_EQ_INT(ms_hal_can_recv(h, &r), MS_HAL_OK);
        MS_CHECK(r.id == 0x100 && r.data[0] == 1 && r.len == 2 && r.timestamp_us == 1234);
        MS_CHECK_EQ_INT(ms_hal_can_recv(h, &r), MS_HAL_OK);
        MS_CHECK(r.id == 0x101 && r.data[0] == 2);
        MS_CHECK_EQ_INT(ms_hal_can_recv(h, &r), MS_HAL_EMPTY);
    }
    ms_hal_errors e;
    MS_CHECK_EQ_INT(ms_hal_can_get_errors(&a, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.tx_frames, 2);
    MS_CHECK_EQ_INT(ms_hal_can_get_errors(&b, &e), MS_HAL_OK);
    MS_CHECK_EQ_INT(e.rx_frames, 2);
}

static void test_filters_and_bad_frames(void)
{
    ms_mem_bus bus;
    ms_mem_bus_init(&bus);
    ms_hal a, b;
    ms_mem_bus_add_node(&bus, &a, NULL);
    ms_mem_bus_add_node(&bus, &b, NULL);
    const uint32_t ids[] = { 0x101 };
    MS_CHECK_EQ_INT(ms_hal_can_set_filters(&b, ids, 1), MS_HAL_OK);
    ms_can_frame f = mk(0x100, 1), g = mk(0x101, 2), r;
    ms_can_frame ext = mk(0x101, 3);
    ext.flags = MS_CAN_FLAG_EXTENDED;
    ms_hal_can_send(&a, &f);
    ms_hal_can_send(&a, &ext);
    ms_hal_can_send(&a, &g);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
    MS_CHECK(r.id == 0x101 && r.data[0] == 2 && r.flags == 0);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_EMPTY);
    const uint32_t bad[] = { 0x800 };
    MS_CHECK_EQ_INT(ms_hal_can_set_filters(&b, bad, 1), MS_HAL_EINVAL);
    f.len = 9;
    MS_CHECK_EQ_INT(ms_hal_can_send(&a, &f), MS_HAL_EINVAL);
    f = mk(0x800, 0);
    MS_CHECK_EQ_INT(ms_hal_can_send(&a, &f), MS_HAL_EINVAL);
    MS_CHECK_EQ_INT(ms_hal_can_set_filters(&b, NULL, 0), MS_HAL_OK);  /* accept all again */
    f = mk(0x7FF, 0);
    ms_hal_can_send(&a, &f);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
}

static void test_queue_bound_counts_overflow(void)
{
    ms_mem_bus bus;
    ms_mem_bus_init(&bus);
    ms_hal a, b;
    unsigned ib;
    ms_mem_bus_add_node(&bus, &a, NULL);
    ms_mem_bus_add_node(&bus, &b, &ib);
    ms_can_frame f = mk(0x10, 0), r;
    for (unsigned i = 0; i < MS_MEM_QUEUE_LEN + 5; i++) {
        f.data[0] = (uint8_t)i;
        MS_CHECK_EQ_INT(ms_hal_can_send(&a, &f), MS_HAL_OK);
    }
    MS_CHECK_EQ_INT(ms_mem_bus_pending(&bus, ib), MS_MEM_QUEUE_LEN);
    ms_hal_errors e;
    ms_hal_can_get_errors(&b, &e);
    MS_CHECK_EQ_INT(e.rx_overflow, 5);
    unsigned n = 0;
    while (ms_hal_can_recv(&b, &r) == MS_HAL_OK) {
        MS_CHECK_EQ_INT(r.data[0], n);  /* the oldest frames are kept, in order */
        n++;
    }
    MS_CHECK_EQ_INT(n, MS_MEM_QUEUE_LEN);
}

static void test_simulated_clock_and_sleep(void)
{
    ms_mem_bus bus;
    ms_mem_bus_init(&bus);
    ms_hal a;
    ms_mem_bus_add_node(&bus, &a, NULL);
    uint64_t t;
    MS_CHECK_EQ_INT(ms_hal_now_us(&a, &t), MS_HAL_OK);
    MS_CHECK_EQ_INT(t, 0);
    MS_CHECK_EQ_INT(ms_hal_sleep_until_us(&a, 10000), MS_HAL_OK);
    ms_hal_now_us(&a, &t);
    MS_CHECK_EQ_INT(t, 10000);
    ms_hal_sleep_until_us(&a, 5000);  /* in the past: no change */
    ms_hal_now_us(&a, &t);
    MS_CHECK_EQ_INT(t, 10000);
    ms_mem_bus_advance(&bus, 7);
    ms_hal_now_us(&a, &t);
    MS_CHECK_EQ_INT(t, 10007);
}

static void test_fault_plan_drop_corrupt_delay(void)
{
    ms_mem_bus bus;
    ms_mem_bus_init(&bus);
    ms_hal a, b;
    ms_mem_bus_add_node(&bus, &a, NULL);
    ms_mem_bus_add_node(&bus, &b, NULL);
    ms_mem_simple_faults plan = { 0x100, 1, 2, 1, 1, 0x0F, 1, 500, 0, 0, 0, 0 };
    ms_mem_bus_set_fault_hook(&bus, ms_mem_simple_fault_hook, &plan);
    ms_can_frame f = mk(0x100, 0), other = mk(0x55, 9), r;
    for (uint8_t i = 0; i < 6; i++) {
        f.data[0] = i;
        ms_hal_can_send(&a, &f);
    }
    ms_hal_can_send(&a, &other);  /* other ids pass untouched */
    /* 0 passes, 1-2 dropped, 3 corrupted, 4 delayed by 500 us, 5 passes */
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
    MS_CHECK(r.data[0] == 0 && r.data[1] == 0xAB);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
    MS_CHECK(r.data[0] == 3 && r.data[1] == (0xAB ^ 0x0F));
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
    MS_CHECK_EQ_INT(r.data[0], 5);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
    MS_CHECK_EQ_INT(r.id, 0x55);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_EMPTY);
    ms_mem_bus_advance(&bus, 499);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_EMPTY);
    ms_mem_bus_advance(&bus, 1);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
    MS_CHECK(r.data[0] == 4 && r.timestamp_us == 500);
    MS_CHECK(plan.dropped == 2 && plan.corrupted == 1 && plan.delayed == 1 && plan.seen == 6);
}

static void test_bus_off_injection(void)
{
    ms_mem_bus bus;
    ms_mem_bus_init(&bus);
    ms_hal a, b;
    unsigned ia;
    ms_mem_bus_add_node(&bus, &a, &ia);
    ms_mem_bus_add_node(&bus, &b, NULL);
    ms_mem_bus_inject_error(&bus, ia, MS_MEM_ERR_PASSIVE);
    ms_mem_bus_inject_error(&bus, ia, MS_MEM_ERR_BUS_OFF);
    ms_can_frame f = mk(0x100, 0), r;
    MS_CHECK_EQ_INT(ms_hal_can_send(&a, &f), MS_HAL_EBUSOFF);
    MS_CHECK_EQ_INT(ms_hal_can_send(&b, &f), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&a, &r), MS_HAL_EMPTY);  /* bus-off hears nothing */
    ms_hal_errors e;
    ms_hal_can_get_errors(&a, &e);
    MS_CHECK(e.bus_off == 1 && e.error_passive == 1 && e.error_frames == 2 && e.tec == 255);
    ms_mem_bus_inject_error(&bus, ia, MS_MEM_ERR_RESTART);
    MS_CHECK_EQ_INT(ms_hal_can_send(&a, &f), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
}

/* The optional wait-for-frame and controller-state operations. */
static void test_wait_and_state(void)
{
    ms_mem_bus bus;
    ms_mem_bus_init(&bus);
    ms_hal a, b;
    ms_mem_bus_add_node(&bus, &a, NULL);
    ms_mem_bus_add_node(&bus, &b, NULL);
    bool readable = true;
    /* nothing queued: the wait sleeps to the deadline (the simulated clock jumps) */
    MS_CHECK_EQ_INT(ms_hal_can_wait(&b, 700, &readable), MS_HAL_OK);
    MS_CHECK(!readable);
    uint64_t t = 0;
    ms_hal_now_us(&b, &t);
    MS_CHECK_EQ_INT(t, 700);
    /* a frame queued: readable at once, the clock stays */
    ms_can_frame f = mk(0x100, 1), r;
    ms_hal_can_send(&a, &f);
    MS_CHECK_EQ_INT(ms_hal_can_wait(&b, 5000, &readable), MS_HAL_OK);
    MS_CHECK(readable);
    ms_hal_now_us(&b, &t);
    MS_CHECK_EQ_INT(t, 700);
    MS_CHECK_EQ_INT(ms_hal_can_recv(&b, &r), MS_HAL_OK);
    /* a delayed frame becomes receivable by the deadline: the wait releases it */
    ms_mem_simple_faults plan = { 0x100, 0, 0, 0, 0, 0, 1, 300, 0, 0, 0, 0 };
    ms_mem_bus_set_fault_hook(&bus, ms_mem_simple_fault_hook, &plan);
    ms_hal_can_send(&a, &f);
    MS_CHECK_EQ_INT(ms_hal_can_wait(&b, 2000, &readable), MS_HAL_OK);
    MS_CHECK(readable);
    /* the controller state follows the injected events */
    ms_can_state st = MS_CAN_BUS_OFF;
    MS_CHECK_EQ_INT(ms_hal_can_state(&b, &st), MS_HAL_OK);
    MS_CHECK_EQ_INT(st, MS_CAN_ERROR_ACTIVE);
    ms_mem_bus_inject_error(&bus, 1, MS_MEM_ERR_PASSIVE);
    ms_hal_can_state(&b, &st);
    MS_CHECK_EQ_INT(st, MS_CAN_ERROR_PASSIVE);
    ms_mem_bus_inject_error(&bus, 1, MS_MEM_ERR_BUS_OFF);
    ms_hal_can_state(&b, &st);
    MS_CHECK_EQ_INT(st, MS_CAN_BUS_OFF);
    MS_CHECK(!strcmp(ms_can_state_name(st), "bus_off"));
    ms_mem_bus_inject_error(&bus, 1, MS_MEM_ERR_RESTART);
    ms_hal_can_state(&b, &st);
    MS_CHECK_EQ_INT(st, MS_CAN_ERROR_ACTIVE);
    /* a platform without the optional operations says so */
    ms_hal_ops bare = *a.ops;
    bare.can_wait = NULL;
    bare.can_state = NULL;
    const ms_hal h = { &bare, a.ctx };
    MS_CHECK_EQ_INT(ms_hal_can_wait(&h, 10, &readable), MS_HAL_ENOTSUP);
    MS_CHECK(!readable);
    MS_CHECK_EQ_INT(ms_hal_can_state(&h, &st), MS_HAL_ENOTSUP);
}

static void test_node_limit(void)
{
    ms_mem_bus bus;
    ms_mem_bus_init(&bus);
    ms_hal h;
    for (unsigned i = 0; i < MS_MEM_MAX_NODES; i++)
        MS_CHECK_EQ_INT(ms_mem_bus_add_node(&bus, &h, NULL), MS_HAL_OK);
    MS_CHECK_EQ_INT(ms_mem_bus_add_node(&bus, &h, NULL), MS_HAL_EBUSY);
}

int main(void)
{
    MS_RUN(test_delivery_not_to_self_in_order);
    MS_RUN(test_filters_and_bad_frames);
    MS_RUN(test_queue_bound_counts_overflow);
    MS_RUN(test_simulated_clock_and_sleep);
    MS_RUN(test_fault_plan_drop_corrupt_delay);
    MS_RUN(test_bus_off_injection);
    MS_RUN(test_wait_and_state);
    MS_RUN(test_node_limit);
    return ms_test_finish();
}
