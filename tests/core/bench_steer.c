/* bench_steer.c - cost of one step of the 8-wheel steering core.
 *
 *   build/tests/bench_steer            key=value figures + a human table
 *   build/tests/bench_steer --steps N  (internal) run N steps only, for callgrind
 *
 * core_step_ns: median over 15 runs of the mean host time of one
 * ms_steer_step() on the reference 8x8 (Ackermann mapping, 10 km/h so all
 * four axles are active, a moving demand: the most expensive path).
 * core_step_instructions: instructions per step counted by callgrind
 * (--toggle-collect=ms_steer_step, inclusive), when valgrind is installed.
 * core_state_bytes: sizeof(ms_steer), the caller-owned state.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ms_bench.h"
#include "ms_steer.h"

#define TABLE 256

static ms_q29_t demand_table[TABLE];

static void make_table(void)
{
    /* A triangle wave over the full range (integer, deterministic). */
    for (int i = 0; i < TABLE; i++) {
        int t = i < TABLE / 2 ? i : TABLE - i;
        demand_table[i] = (ms_q29_t)((int64_t)MS_Q29_ONE * (4 * t - TABLE) / TABLE);
    }
}

static volatile int32_t sink;

static void run_steps(ms_steer *s, ms_mapping map, long n)
{
    ms_steer_input in;
    memset(&in, 0, sizeof in);
    in.demand_kind = MS_DEMAND_FRACTION;
    in.speed_valid = true;
    in.speed_mps = MS_Q16_KMH_MILLI(10000);
    in.mapping = map;
    uint32_t now = 0;
    ms_steer_output o;
    for (long k = 0; k < n; k++) {
        now += ms_steer_params_of(s)->step_us;
        in.demand = demand_table[k & (TABLE - 1)];
        in.demand_time_us = in.speed_time_us = now;
        (void)ms_steer_step(s, &in, now, &o);
        sink += o.angle_rad[0][0];
    }
}

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median_ns(ms_steer *s, ms_mapping map)
{
    enum { RUNS = 15, STEPS = 20000 };
    double t[RUNS];
    run_steps(s, map, STEPS); /* warm-up */
    for (int r = 0; r < RUNS; r++) {
        double t0 = now_ns();
        run_steps(s, map, STEPS);
        t[r] = (now_ns() - t0) / STEPS;
    }
    qsort(t, RUNS, sizeof t[0], cmp_d);
    return t[RUNS / 2];
}

int main(int argc, char **argv)
{
    long child_steps = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
            child_steps = strtol(argv[++i], NULL, 10);
            if (child_steps <= 0) {
                fprintf(stderr, "bench_steer: --steps must be a positive integer, got '%s'\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--help") == 0) {
            printf("usage: %s [--steps N]\n  prints core_step_ns=, core_step_instructions= (callgrind), "
                   "core_state_bytes=\n  --steps N: run N steps only (used under callgrind)\n", argv[0]);
            return 0;
        } else {
            fprintf(stderr, "bench_steer: unknown argument '%s' (allowed: --steps N, --help)\n", argv[i]);
            return 2;
        }
    }
    make_table();
    ms_steer s;
    if (ms_steer_init(&s, &ms_cfg_original, &ms_steer_params_default) != MS_STEER_OK) {
        fprintf(stderr, "bench_steer: init of the reference configuration failed\n");
        return 1;
    }
    if (child_steps) {
        run_steps(&s, MS_MAP_ACKERMANN, child_steps);
        return 0;
    }
    fprintf(stderr, "bench_steer: timing...\n");
    double ns = median_ns(&s, MS_MAP_ACKERMANN);
    double ns_lin = median_ns(&s, MS_MAP_LINEAR);
    fprintf(stderr, "bench_steer: callgrind...\n");
    double ir = ms_bench_callgrind_per_step("ms_steer_step", 2000, NULL);
    printf("core_step_ns=%.1f\n", ns);
    printf("core_step_ns_linear=%.1f\n", ns_lin);
    if (ir > 0)
        printf("core_step_instructions=%.0f\n", ir);
    else
        fprintf(stderr, "bench_steer: valgrind not available, core_step_instructions not measured\n");
    printf("core_state_bytes=%zu\n", sizeof(ms_steer));
    printf("# steering core, reference 8x8, one ms_steer_step()\n");
    printf("#   %-28s %10.1f ns (median of 15 x 20000 steps)\n", "Ackermann, all axles", ns);
    printf("#   %-28s %10.1f ns\n", "linear, all axles", ns_lin);
    if (ir > 0)
        printf("#   %-28s %10.0f instructions (callgrind)\n", "Ackermann, all axles", ir);
    printf("#   %-28s %10zu bytes\n", "state (ms_steer)", sizeof(ms_steer));
    return 0;
}
