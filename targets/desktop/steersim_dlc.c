/* steersim_dlc.c - `steersim dlc` (NATO double lane change) and `steersim slc`
 * (single lane change): eq. 5.1 through the steering core into the vehicle
 * model, the course cost and the lane-change report (METHOD.md section 5). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_cli.h"
#include "ms_atomic_file.h"
#include "ms_dlc.h"
#include "ms_plots.h"
#include "ms_report.h"
#include "ms_steercfg.h"
#include "ms_tirfile.h"
#include "ms_trace.h"
#include "ms_vehfile.h"
#include "steersim.h"

static void usage(FILE *f, const void *ctx)
{
    const char *cmd = ctx;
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
            "  --config FILE      maximum angles from a steering-configuration file (steeropt's\n"
            "                     best.cfg, format in sim/ms_cfgfile.h); instead of --angles\n"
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

/* --params: 8 numbers, or 4 for the single lane change (8 accepted too). */
typedef struct {
    bool single;
    ms_lane_params *lp;
} params_dst;

static int opt_params(const char *prog, const char *opt, const char *v, void *dst)
{
    const params_dst *d = dst;
    double p[MS_LANE_N_PARAMS + 1] = { 0 };
    const int n = ms_cli_numbers(v, p, MS_LANE_N_PARAMS + 1);
    if (n != MS_LANE_N_PARAMS && !(d->single && n == 4)) {
        fprintf(stderr, "%s: %s: '%s' is not %d comma-separated numbers (%s)\n", prog, opt, v,
                d->single ? 4 : MS_LANE_N_PARAMS, d->single ? "a1,b1,c1,d1" : "a1,b1,c1,d1,a2,b2,c2,d2");
        return MS_CLI_USAGE;
    }
    for (int k = n; k < MS_LANE_N_PARAMS; k++)
        p[k] = 0.0;
    ms_lane_params_from_array(d->lp, p);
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
    const char *angles = NULL, *config = NULL;
    const char *csv = NULL, *svg = NULL, *vehfile = NULL, *tirfile = NULL;
    double interval = 0.01;

    double speed_kmh = 0.0, period_ms = 0.0;
    int speed_given = 0, period_given = 0, model = 0, basis = 0;
    params_dst pd = { o.single, &lp };
    const ms_opt opts[] = {
        { .name = "--params", .kind = MS_OPT_CUSTOM, .dst = &pd, .parse = opt_params },
        { .name = "--angles", .kind = MS_OPT_STRING, .dst = &angles },
        { .name = "--config", .kind = MS_OPT_STRING, .dst = &config },
        { .name = "--speed", .kind = MS_OPT_DOUBLE, .dst = &speed_kmh, .lo = 1.8, .hi = 120.0,
          .allowed = "1.8 .. 120 km/h", .given = &speed_given },
        { .name = "--duration", .kind = MS_OPT_DOUBLE, .dst = &o.duration_s, .lo = 1e-3, .hi = 600.0,
          .allowed = "0.001 .. 600 s" },
        { .name = "--start", .kind = MS_OPT_DOUBLE, .dst = &o.course_start_m, .lo = 0.0, .hi = 1000.0,
          .allowed = "0 .. 1000 m" },
        { .name = "--dt", .kind = MS_OPT_DOUBLE, .dst = &o.dt_s, .lo = 1e-5, .hi = 0.01,
          .allowed = "1e-5 .. 0.01 s, dividing 0.01 s" },
        { .name = "--vehicle", .kind = MS_OPT_STRING, .dst = &vehfile },
        { .name = "--tire", .kind = MS_OPT_STRING, .dst = &tirfile },
        { .name = "--steer-period-ms", .kind = MS_OPT_DOUBLE, .dst = &period_ms, .lo = 0.001, .hi = 100.0,
          .allowed = "0.001 .. 100 ms, a multiple of dt", .given = &period_given },
        { .name = "--csv-interval", .kind = MS_OPT_DOUBLE, .dst = &interval, .lo = 0.0, .hi = 10.0,
          .allowed = "0 .. 10 s" },
        { .name = "--model", .kind = MS_OPT_CHOICE, .dst = &model, .allowed = "nonlinear, bicycle" },
        { .name = "--lane-basis", .kind = MS_OPT_CHOICE, .dst = &basis, .allowed = "width, track" },
        { .name = "--csv", .kind = MS_OPT_STRING, .dst = &csv },
        { .name = "--svg", .kind = MS_OPT_STRING, .dst = &svg },
    };
    char prog[32];
    snprintf(prog, sizeof prog, "steersim %s", cmd);
    const int pr = ms_cli_parse(prog, argc, argv, 1, opts, sizeof opts / sizeof opts[0], usage, cmd, NULL);
    if (pr)
        return pr == MS_CLI_HELP ? 0 : pr;
    if (speed_given)
        o.speed_mps = speed_kmh / 3.6;
    if (period_given)
        o.steer_period_us = (uint32_t)lrint(period_ms * 1000.0);
    o.model = model ? MS_MODEL_BICYCLE : MS_MODEL_NONLINEAR;
    o.lane_basis = basis ? MS_DLC_BASIS_TRACK : MS_DLC_BASIS_WIDTH;

    ms_vehicle_params vp = ms_vehicle_ref8x8;
    char verr[1024];
    /* the outputs are checked before the run: a path that cannot be written fails now */
    const char *const outs[2] = {csv, svg}, *const out_opt[2] = {"--csv", "--svg"};
    if (ms_cli_outputs_ok(prog, outs, out_opt, 2))
        return 2;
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
    const bool have_angles = angles || config;
    if (have_angles && ms_steercfg_from_args(angles, config, vp.n_axles, NULL, angles_mdeg, verr, sizeof verr) != 0) {
        fprintf(stderr, "steersim %s: %s\n", cmd, verr);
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
