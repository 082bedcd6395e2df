/* steersim_dlc.c - `steersim dlc` (NATO double lane change) and `steersim slc`
 * (single lane change): eq. 5.1 through the steering core into the vehicle
 * model, the course cost and the lane-change report (METHOD.md section 5). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_dlc.h"
#include "ms_plots.h"
#include "ms_report.h"
#include "ms_textfile.h"
#include "ms_tirfile.h"
#include "ms_trace.h"
#include "ms_vehfile.h"
#include "steersim.h"

static void usage(FILE *f, const char *cmd)
{
    int single = !strcmp(cmd, "slc");
    fprintf(f,
            "usage: steersim %s [options]\n"
            "%s at constant speed on the built-in reference 8x8\n(or --vehicle FILE):\n"
            "eq. 5.1%s gives axle 1's reference wheel angle; the steering core maps it to every\n"
            "wheel (Ackermann; above its AWS speed limit the rear axles stay at 0).\n"
            "options:\n"
            "  --params %s\n"
            "                     eq. 5.1 parameters, deg and s (default: the built-in example\n"
            "                     %s, docs/maneuvers.md)\n"
            "  --angles L1,L2,L3,L4,R1,R2,R3,R4\n"
            "                     maximum wheel angles, deg, thesis signs, left turn (default: the\n"
            "                     lane-change study's -29,-16,13.7,27,-26.5,-13.6,8.39,23)\n"
            "  --speed KMH        target speed (default 80; allowed 1.8 .. 120)\n"
            "  --duration S       simulated time (default 20; allowed (0, 600])\n"
            "  --start M          course start ahead of the initial CoG (default 42)\n"
            "  --dt S             model step, must divide 0.01 (default 0.001)\n"
            "  --model NAME       nonlinear (default) or bicycle\n"
            "  --vehicle FILE     vehicle file (data/ref8x8.veh is the built-in one)\n"
            "  --tire FILE        PAC2002 .tir file (overrides the vehicle file's)\n"
            "  --steer-period-ms MS  steering core period (default 10; a multiple of dt)\n"
            "  --lane-basis B     width (default: B = the vehicle's overall width, as\n"
            "                     METHOD.md 5 and AVTP 03-160 size the lanes) or track\n"
            "                     (B = the widest axle track, the thesis code's; not the standard's)\n"
            "  --csv FILE         time series (one row per --interval), header with units\n"
            "  --svg FILE         plot: course, corner paths, violations, time plots\n"
            "  --csv-interval S   CSV/SVG sampling interval (default 0.01; >= dt)\n"
            "  --help             this text\n"
            "output: key=value lines (cost=, passed=, min_clearance_mm=, lift_off=, ...) then a table.\n"
            "cost = sum over the 4 body corners and every 10 ms sample of the distance (mm)\n"
            "outside the allowed band; 0 = clean pass.  exit status: 0 run done (pass or not),\n"
            "1 run failed, 2 usage error.\n",
            cmd, single ? "Single lane change (METHOD.md 5, first half of eq. 5.1)" : "NATO double lane change (METHOD.md 5)",
            single ? " (first bracket)" : "", single ? "a1,b1,c1,d1" : "a1,b1,c1,d1,a2,b2,c2,d2",
            single ? "2.907,2.674,3.824,3.316" : "3.344342,2.802952,3.716595,3.327223,3.000874,4.473661,4.27285,5.192396");
}

/* Parse a comma-separated list of exactly n numbers; 0 or -1. */
static int parse_list(const char *s, double *v, int n)
{
    double t[2 * MS_MAX_AXLES > MS_LANE_N_PARAMS ? 2 * MS_MAX_AXLES : MS_LANE_N_PARAMS];
    if (n > (int)(sizeof t / sizeof t[0]) || ms_text_numbers(s, t, n) != n)   /* decimal, read whole */
        return -1;
    memcpy(v, t, (size_t)n * sizeof *v);
    return 0;
}

static int parse_num(const char *opt, const char *s, double lo, double hi, const char *range, double *v)
{
    double x = 0.0;
    if (ms_text_number(s, &x) != 0 || x < lo || x > hi) {   /* decimal only, finite */
        fprintf(stderr, "steersim: %s: '%s' is not allowed (allowed: %s)\n", opt, s, range);
        return -1;
    }
    *v = x;
    return 0;
}

int steersim_dlc_main(int argc, char **argv, int single)
{
    const char *cmd = single ? "slc" : "dlc";
    ms_dlc_opts o;
    ms_dlc_opts_default(&o);
    o.single = single != 0;
    ms_lane_params lp = ms_lane_params_example;
    if (single)
        lp = ms_lane_params_example_single;
    int32_t angles_mdeg[2 * MS_MAX_AXLES];
    bool have_angles = false;
    int n_angles = 0;
    const char *csv = NULL, *svg = NULL, *vehfile = NULL, *tirfile = NULL;
    double interval = 0.01;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout, cmd);
            return 0;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "steersim %s: unknown option or missing value: '%s' (see --help)\n", cmd, a);
            return 2;
        }
        const char *v = argv[++i];
        double x;
        if (!strcmp(a, "--params")) {
            double p[MS_LANE_N_PARAMS] = { 0 };
            int n = single ? 4 : MS_LANE_N_PARAMS;
            if (parse_list(v, p, n) != 0 && !(single && parse_list(v, p, MS_LANE_N_PARAMS) == 0)) {
                fprintf(stderr, "steersim %s: --params: '%s' is not %d comma-separated numbers (%s)\n", cmd, v, n,
                        single ? "a1,b1,c1,d1" : "a1,b1,c1,d1,a2,b2,c2,d2");
                return 2;
            }
            ms_lane_params_from_array(&lp, p);
        } else if (!strcmp(a, "--angles")) {
            double d[2 * MS_MAX_AXLES];
            n_angles = 0;
            for (int n = 2; n <= 2 * MS_MAX_AXLES; n += 2)
                if (parse_list(v, d, n) == 0)
                    n_angles = n;
            if (n_angles == 0) {
                fprintf(stderr, "steersim %s: --angles: '%s' is not 2 x n_axles comma-separated numbers "
                                "(deg, order L1..Ln,R1..Rn)\n", cmd, v);
                return 2;
            }
            for (int k = 0; k < n_angles; k++) {
                if (fabs(d[k]) > 89.0) {
                    fprintf(stderr, "steersim %s: --angles: value %d (%g deg) outside -89 .. 89 deg\n", cmd, k + 1,
                            d[k]);
                    return 2;
                }
                angles_mdeg[k] = (int32_t)lrint(d[k] * 1000.0);
            }
            have_angles = true;
        } else if (!strcmp(a, "--speed")) {
            if (parse_num(a, v, 1.8, 120.0, "1.8 .. 120 km/h", &x))
                return 2;
            o.speed_mps = x / 3.6;
        } else if (!strcmp(a, "--duration")) {
            if (parse_num(a, v, 1e-3, 600.0, "0.001 .. 600 s", &x))
                return 2;
            o.duration_s = x;
        } else if (!strcmp(a, "--start")) {
            if (parse_num(a, v, 0.0, 1000.0, "0 .. 1000 m", &x))
                return 2;
            o.course_start_m = x;
        } else if (!strcmp(a, "--dt")) {
            if (parse_num(a, v, 1e-5, 0.01, "1e-5 .. 0.01 s, dividing 0.01 s", &x))
                return 2;
            o.dt_s = x;
        } else if (!strcmp(a, "--vehicle")) {
            vehfile = v;
        } else if (!strcmp(a, "--tire")) {
            tirfile = v;
        } else if (!strcmp(a, "--steer-period-ms")) {
            if (parse_num(a, v, 0.001, 100.0, "0.001 .. 100 ms, a multiple of dt", &x))
                return 2;
            o.steer_period_us = (uint32_t)lrint(x * 1000.0);
        } else if (!strcmp(a, "--csv-interval")) {
            if (parse_num(a, v, 0.0, 10.0, "0 .. 10 s", &x))
                return 2;
            interval = x;
        } else if (!strcmp(a, "--model")) {
            if (!strcmp(v, "nonlinear"))
                o.model = MS_MODEL_NONLINEAR;
            else if (!strcmp(v, "bicycle"))
                o.model = MS_MODEL_BICYCLE;
            else {
                fprintf(stderr, "steersim %s: --model: '%s' is not allowed (allowed: nonlinear, bicycle)\n", cmd, v);
                return 2;
            }
        } else if (!strcmp(a, "--lane-basis")) {
            if (!strcmp(v, "width"))
                o.lane_basis = MS_DLC_BASIS_WIDTH;
            else if (!strcmp(v, "track"))
                o.lane_basis = MS_DLC_BASIS_TRACK;
            else {
                fprintf(stderr, "steersim %s: --lane-basis: '%s' is not allowed (allowed: width, track)\n", cmd, v);
                return 2;
            }
        } else if (!strcmp(a, "--csv")) {
            csv = v;
        } else if (!strcmp(a, "--svg")) {
            svg = v;
        } else {
            fprintf(stderr, "steersim %s: unknown option '%s' (see --help)\n", cmd, a);
            return 2;
        }
    }

    ms_vehicle_params vp = ms_vehicle_ref8x8;
    char verr[1024];
    /* the outputs are checked before the run: a path that cannot be written fails now */
    const char *const outs[2] = {csv, svg}, *const out_opt[2] = {"--csv", "--svg"};
    for (int k = 0; k < 2; k++)
        if (outs[k] && ms_atomic_check_target(outs[k], verr, sizeof verr) != 0) {
            fprintf(stderr, "steersim %s: %s: %s: %s\n", cmd, out_opt[k], outs[k], verr);
            return 2;
        }
    if (vehfile && ms_vehfile_load(vehfile, &vp, verr, sizeof verr) != 0) {
        fprintf(stderr, "steersim %s: --vehicle: %s\n", cmd, verr);
        return 2;
    }
    if (tirfile) {
        if (ms_tirfile_load(tirfile, &vp.tire, verr, sizeof verr) != 0) {
            fprintf(stderr, "steersim %s: --tire: %s\n", cmd, verr);
            return 2;
        }
        ms_vehicle_error ve;
        if (ms_vehicle_check(&vp, &ve) != MS_VEH_OK) {
            fprintf(stderr, "steersim %s: vehicle with this tire: %s: %s\n", cmd, ve.field ? ve.field : "?",
                    ms_vehicle_status_name(ve.code));
            return 2;
        }
    }
    if (have_angles && n_angles != 2 * vp.n_axles) {
        fprintf(stderr, "steersim %s: --angles: %d values given, the vehicle has %u axles (needs %u)\n", cmd,
                n_angles, (unsigned)vp.n_axles, 2u * vp.n_axles);
        return 2;
    }
    ms_lane_check why;
    if (!ms_lane_params_validate(&lp, o.single, &why)) {
        double pv[MS_LANE_N_PARAMS];
        ms_lane_params_to_array(&lp, pv);
        fprintf(stderr, "steersim %s: --params: %s = %g: %s\n", cmd, ms_lane_param_name(why.param),
                pv[why.param >= 0 && why.param < MS_LANE_N_PARAMS ? why.param : 0], why.rule);
        return 2;
    }

    ms_trace tr;
    ms_trace_sample *buf = NULL;
    if (csv || svg) {
        if (interval > 0.0 && interval < o.dt_s)
            interval = o.dt_s;
        size_t cap = (size_t)(o.duration_s / (interval > 0.0 ? interval : o.dt_s)) + 4;
        buf = calloc(cap, sizeof *buf);
        if (!buf) {
            fprintf(stderr, "steersim %s: out of memory for %zu trace samples\n", cmd, cap);
            return 1;
        }
        ms_trace_init(&tr, buf, cap, interval, vp.n_axles);
    }
    ms_dlc_result r;
    fprintf(stderr, "steersim %s: simulating %.1f s at %.1f km/h...\n", cmd, o.duration_s, o.speed_mps * 3.6);
    ms_dlc_status st =
        ms_dlc_run_local(&vp, &o, &lp, have_angles ? angles_mdeg : NULL, buf ? &tr : NULL, &r);
    if (st == MS_DLC_E_OPTS || st == MS_DLC_E_PARAMS || st == MS_DLC_E_CONFIG || st == MS_DLC_E_COURSE) {
        fprintf(stderr, "steersim %s: %s: %s: %s\n", cmd, ms_dlc_status_name(st), r.field, r.rule);
        free(buf);
        return 2;
    }
    if (st != MS_DLC_OK) {
        fprintf(stderr, "steersim %s: %s at t = %.3f s: %s %s (figures below cover the part simulated)\n", cmd,
                ms_dlc_status_name(st), r.simulated_s, r.field, r.rule);
    }

    ms_report_dlc(stdout, &o, &lp, &r);

    int rc = st == MS_DLC_OK ? 0 : 1;
    char err[300];
    if (csv && buf) {
        if (ms_trace_write_csv(&tr, csv, err, sizeof err) != 0) {
            fprintf(stderr, "steersim %s: --csv: %s\n", cmd, err);
            rc = 1;
        } else {
            fprintf(stderr, "steersim %s: wrote %s (%zu rows%s)\n", cmd, csv, tr.n,
                    tr.dropped ? ", some dropped" : "");
        }
    }
    if (svg && buf) {
        char title[128];
        snprintf(title, sizeof title, "steersim %s", cmd);
        if (ms_plot_dlc_svg(svg, &tr, &r, &vp, title, err, sizeof err) != 0) {
            fprintf(stderr, "steersim %s: --svg: %s\n", cmd, err);
            rc = 1;
        } else {
            fprintf(stderr, "steersim %s: wrote %s\n", cmd, svg);
        }
    }
    free(buf);
    return rc;
}
