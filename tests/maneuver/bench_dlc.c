/* bench_dlc.c - wall time of one lane-change evaluation (median of repeated runs),
 * full 20 s and with the GA's early stop; key=value lines for `make bench`. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "ms_dlc.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_ms(const ms_dlc_opts *o, int n)
{
    double t[64];
    if (n < 1 || n > (int)(sizeof t / sizeof t[0]))
        return NAN;
    ms_dlc_result r;
    for (int i = 0; i < n; i++) {
        double t0 = now_s();
        ms_dlc_run_local(&ms_vehicle_ref8x8, o, &ms_lane_params_example, NULL, NULL, &r);
        t[i] = 1e3 * (now_s() - t0);
    }
    qsort(t, (size_t)n, sizeof t[0], cmp);
    return t[n / 2];
}

int main(void)
{
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    double full = median_ms(&o, 21);
    o.stop_after_course = true;
    double early = median_ms(&o, 21);
    printf("dlc_eval_full_20s_ms_median=%.3f\n", full);
    printf("dlc_eval_early_stop_ms_median=%.3f\n", early);
    printf("dlc_evals_per_s_one_thread_early_stop=%.0f\n", 1e3 / early);
    printf("dlc_model_dt_s=%g\n", MS_DLC_DEFAULT_DT_S);
    return 0;
}
