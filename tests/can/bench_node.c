/* bench_node.c - one node cycle on the in-memory HAL: the plant encodes speed +
 * demand, the node decodes and checks them (E2E), runs one core step and
 * encodes wheel commands + status, the plant drains them.  Prints key=value:
 * the median over repeats of the mean time per cycle. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "mem/ms_hal_mem.h"
#include "ms_node.h"

#define CYCLES 20000
#define REPEATS 9

static ms_mem_bus bus;
static ms_node node;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    double per[REPEATS];
    unsigned long sink = 0;
    for (int r = 0; r < REPEATS; r++) {
        ms_hal plant, ecu;
        ms_mem_bus_init(&bus);
        ms_mem_bus_add_node(&bus, &plant, NULL);
        ms_mem_bus_add_node(&bus, &ecu, NULL);
        if (ms_node_init(&node, &ms_cfg_original, &ms_steer_params_default, &ms_node_cfg_default) != MS_NODE_OK)
            return 1;
        double t0 = now_s();
        for (uint32_t k = 0; k < CYCLES; k++) {
            ms_mem_bus_set_time(&bus, (uint64_t)k * 10000u);
            ms_can_frame f, out[MS_NODE_MAX_TX];
            ms_msg_speed s = { true, 182044, (uint16_t)k };
            ms_proto_encode_speed(&s, (uint8_t)k, &f);
            ms_hal_can_send(&plant, &f);
            int32_t tri = (int32_t)(k % 200u) - 100;
            ms_msg_demand d = { MS_DEMAND_FRACTION, MS_MAP_ACKERMANN, tri * (MS_Q29_ONE / 100), (uint16_t)k };
            ms_proto_encode_demand(&d, (uint8_t)k, &f);
            ms_hal_can_send(&plant, &f);
            while (ms_hal_can_recv(&ecu, &f) == MS_HAL_OK)
                ms_node_rx(&node, &f, (uint32_t)f.timestamp_us);
            size_t n = ms_node_step(&node, k * 10000u, out);
            for (size_t i = 0; i < n; i++)
                ms_hal_can_send(&ecu, &out[i]);
            while (ms_hal_can_recv(&plant, &f) == MS_HAL_OK)
                sink += f.data[0];
        }
        per[r] = (now_s() - t0) / CYCLES;
        if (ms_node_counts(&node)->demand_used != CYCLES) {
            fprintf(stderr, "bench_can_node: demand frames lost\n");
            return 1;
        }
    }
    qsort(per, REPEATS, sizeof per[0], cmp);
    printf("can_node_cycle_ns_median=%.0f\n", per[REPEATS / 2] * 1e9);
    printf("can_node_cycle_ns_min=%.0f\n", per[0] * 1e9);
    printf("can_node_cycles_per_run=%d\ncan_node_runs=%d\n", CYCLES, REPEATS);
    printf("can_node_sizeof_state_bytes=%zu\n", sizeof(ms_node));
    printf("# one node cycle (2 frames in: decode+E2E, core step, 5-6 frames out) on the in-memory HAL: "
           "median %.2f us over %d runs of %d cycles (checksum %lu)\n", per[REPEATS / 2] * 1e6, REPEATS, CYCLES,
           sink & 0xFFu);
    return 0;
}
