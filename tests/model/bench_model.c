/* bench_model.c - speed of the vehicle models (make bench).
 *
 *   build/tests/bench_model                 print the figures below
 *   build/tests/bench_model --steps N MODEL (internal) N model steps, for callgrind
 *
 * sim_realtime_factor: simulated seconds per wall second of the complete
 * 50 s steady turn of the original configuration (steering core in the loop,
 * nonlinear 8x8, default 5 ms step, one thread), median of 15 runs; the same
 * for the bicycle model and for the early-stop option (and the saving).
 * sim_step_instructions: instructions of one ms_vehicle_step (inclusive),
 * counted by callgrind over N steps of the turn, when valgrind is installed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ms_bench.h"
#include "ms_turn.h"

static const int32_t original_mdeg[8] = { -27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000 };

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median wall time of one turn; *sim gets the simulated time. */
static double median_turn(ms_model_kind kind, bool early, double *sim)
{
    enum { RUNS = 15 };
    double t[RUNS];
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    o.model = kind;
    o.early_stop = early;
    for (int i = 0; i < RUNS; i++) {
        ms_turn_result r;
        double t0 = now_s();
        if (ms_turn_run_local(&ms_vehicle_ref8x8, &o, original_mdeg, NULL, &r) != MS_TURN_OK) {
            fprintf(stderr, "bench_model: turn failed: %s\n", r.field ? r.field : "?");
            exit(1);
        }
        t[i] = now_s() - t0;
        *sim = r.simulated_s;
    }
    qsort(t, RUNS, sizeof t[0], cmp);
    return t[RUNS / 2];
}

/* The child under callgrind: N steps of the model in the turn (constant angles). */
static int run_steps(long n, ms_model_kind kind)
{
    ms_model m;
    ms_vehicle_error e;
    ms_vehicle_init_opts ic = { (ms_real)MS_TURN_DEFAULT_DT_S, (ms_real)(10 / 3.6), 0, 0, 0 };
    if (ms_model_init(&m, kind, &ms_vehicle_ref8x8, &ic, &e) != MS_VEH_OK)
        return 1;
    /* thesis L1..L4, R1..R4 -> ISO signs in wheel-index order */
    ms_real w[8];
    for (int a = 0; a < 4; a++) {
        w[2 * a] = (ms_real)(-original_mdeg[a] * 1e-3 * 0.017453292519943295);
        w[2 * a + 1] = (ms_real)(-original_mdeg[4 + a] * 1e-3 * 0.017453292519943295);
    }
    ms_vehicle_out o;
    double acc = 0;
    for (long k = 0; k < n; k++) {
        if (ms_model_step(&m, w, (ms_real)(10 / 3.6), &o, &e) != MS_VEH_OK)
            return 1;
        acc += (double)o.yaw_rate_radps;
    }
    return acc == 12345.678 ? 2 : 0;   /* keep the loop observable */
}

int main(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "--help")) {
        printf("usage: %s [--steps N nonlinear|bicycle]\n  prints sim_realtime_factor=, "
               "sim_step_instructions= and the bicycle/early-stop figures\n", argv[0]);
        return 0;
    }
    if (argc == 4 && !strcmp(argv[1], "--steps")) {
        long n = strtol(argv[2], NULL, 10);
        if (n <= 0 || (strcmp(argv[3], "nonlinear") && strcmp(argv[3], "bicycle"))) {
            fprintf(stderr, "bench_model: --steps N nonlinear|bicycle\n");
            return 2;
        }
        return run_steps(n, strcmp(argv[3], "bicycle") ? MS_MODEL_NONLINEAR : MS_MODEL_BICYCLE);
    }
    if (argc != 1) {
        fprintf(stderr, "bench_model: unknown arguments (see --help)\n");
        return 2;
    }
    double sim_nl, sim_bi, sim_es;
    fprintf(stderr, "bench_model: timing 15 turns per model...\n");
    double t_nl = median_turn(MS_MODEL_NONLINEAR, false, &sim_nl);
    double t_bi = median_turn(MS_MODEL_BICYCLE, false, &sim_bi);
    double t_es = median_turn(MS_MODEL_NONLINEAR, true, &sim_es);
    printf("sim_realtime_factor=%.0f\n", sim_nl / t_nl);
    printf("sim_turn_ms=%.3f\n", t_nl * 1e3);
    printf("sim_realtime_factor_bicycle=%.0f\n", sim_bi / t_bi);
    printf("sim_turn_ms_bicycle=%.3f\n", t_bi * 1e3);
    printf("sim_turn_ms_early_stop=%.3f\n", t_es * 1e3);
    printf("sim_early_stop_simulated_s=%.2f\n", sim_es);
    printf("sim_early_stop_saving_pct=%.1f\n", 100.0 * (1.0 - t_es / t_nl));
    printf("sim_step_s=%g\n", MS_TURN_DEFAULT_DT_S);
    fprintf(stderr, "bench_model: callgrind...\n");
    double ir = ms_bench_callgrind_per_step("ms_vehicle_step", 10000, "nonlinear");
    double irb = ms_bench_callgrind_per_step("ms_bicycle_step", 10000, "bicycle");
    if (ir > 0) {
        printf("sim_step_instructions=%.0f\n", ir);
        printf("sim_step_instructions_bicycle=%.0f\n", irb);
    } else {
        fprintf(stderr, "bench_model: valgrind not available, sim_step_instructions not measured\n");
    }
    printf("sim_state_bytes=%zu\n", sizeof(ms_vehicle));
    return 0;
}
