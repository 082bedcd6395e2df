/* steersim turn - the low-speed steady turn of METHOD.md section 3.
 *
 * Runs the in-process steering core (linear mapping, demand = cubic STEP to
 * full lock over the ramp) on the nonlinear or the bicycle model and prints
 * the turn's figures as key=value lines and a table.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_cfgfile.h"
#include "ms_cli.h"
#include "ms_plots.h"
#include "ms_report.h"
#include "ms_steercfg.h"
#include "ms_tirfile.h"
#include "ms_turn.h"
#include "ms_vehfile.h"
#include "ms_atomic_file.h"
#include "steersim.h"

static void turn_help(FILE *f, const void *ctx)
{
    (void)ctx;
    fprintf(f,
            "usage: steersim turn [options]\n"
            "Low-speed steady turn (METHOD.md section 3) on the built-in reference 8x8\n"
            "unless --vehicle is given.\n"
            "options:\n"
            "  --angles L1,..,Ln,R1,..,Rn  maximum angles, deg, thesis signs (left turn);\n"
            "                        2 per axle; default: the original configuration\n"
            "                        -27,-13.7,13.7,27,-23,-8.39,8.39,23\n"
            "  --config FILE         maximum angles from a configuration file (steeropt's best.cfg,\n"
            "                        format in sim/ms_cfgfile.h); instead of --angles\n"
            "  --speed KMH           target speed, km/h (default 10; allowed 1.8..162, the model's\n"
            "                        0.5..45 m/s; a vehicle that spins out or leaves that range\n"
            "                        ends the run: not steady, lost_reason=, lost_at_s=, exit 3)\n"
            "  --model NAME          nonlinear (default) or bicycle\n"
            "  --vehicle FILE        vehicle file (data/ref8x8.veh is the built-in one)\n"
            "  --tire FILE           PAC2002 .tir file (overrides the vehicle file's)\n"
            "  --duration S          simulated time, s (default 50)\n"
            "  --window S            analysis window start, s (default 25)\n"
            "  --ramp S              steering ramp duration, s (default 10)\n"
            "  --dt S                model step, s (default %g; allowed 1e-5..0.02)\n"
            "  --steer-period-ms MS  steering core period, ms (default 10)\n"
            "  --csv FILE            write the time series (CSV, units in the header)\n"
            "  --csv-interval S      CSV (and SVG) sample interval, s (default 0.05)\n"
            "  --svg FILE            plot: wheel paths, fitted circles, time plots (SVG)\n"
            "  --allow-unsteady      print the figures even when the window is not steady\n"
            "  --early-stop          stop once settled; figures within 0.1 mm / 0.001 deg\n"
            "                        of the full run (the settled circle's own figures)\n"
            "  --help                this text\n"
            "output: key=value lines (radius_mm, radius_lsq_mm, radius_cog_mm, max_slip_deg,\n"
            "max_slip_wheel, lat_acc_cog_g, lat_acc_body_g, roll_deg, yaw_rate_dps, min_fz_n,\n"
            "steady, ...) and a table.  Exit 0 ok, 2 usage error, 1 run error, 3 not steady.\n",
            MS_TURN_DEFAULT_DT_S);
}

int steersim_turn_main(int argc, char **argv)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    ms_vehicle_params vp = ms_vehicle_ref8x8;
    const char *angles = NULL, *config = NULL, *vehfile = NULL, *tirfile = NULL, *csv = NULL, *svg = NULL;
    double csv_interval = 0.05, speed_kmh = 0.0, period_ms = 0.0;
    int allow_unsteady = 0, early = 0, model = 0, speed_given = 0, period_given = 0;
    char err[1024];

    const ms_opt opts[] = {
        { .name = "--angles", .kind = MS_OPT_STRING, .dst = &angles },
        { .name = "--config", .kind = MS_OPT_STRING, .dst = &config },
        { .name = "--speed", .kind = MS_OPT_DOUBLE, .dst = &speed_kmh, .lo = 1.8, .hi = 162.0, .given = &speed_given },
        { .name = "--model", .kind = MS_OPT_CHOICE, .dst = &model, .allowed = "nonlinear, bicycle" },
        { .name = "--vehicle", .kind = MS_OPT_STRING, .dst = &vehfile },
        { .name = "--tire", .kind = MS_OPT_STRING, .dst = &tirfile },
        { .name = "--duration", .kind = MS_OPT_DOUBLE, .dst = &o.duration_s, .lo = 1.0, .hi = 3600.0 },
        { .name = "--window", .kind = MS_OPT_DOUBLE, .dst = &o.window_start_s, .lo = 0.0, .hi = 3600.0 },
        { .name = "--ramp", .kind = MS_OPT_DOUBLE, .dst = &o.ramp_s, .lo = 0.0, .hi = 3600.0 },
        { .name = "--dt", .kind = MS_OPT_DOUBLE, .dst = &o.dt_s, .lo = 1e-5, .hi = 0.02 },
        { .name = "--steer-period-ms", .kind = MS_OPT_DOUBLE, .dst = &period_ms, .lo = 0.001, .hi = 1000.0,
          .given = &period_given },
        { .name = "--csv", .kind = MS_OPT_STRING, .dst = &csv },
        { .name = "--svg", .kind = MS_OPT_STRING, .dst = &svg },
        { .name = "--csv-interval", .kind = MS_OPT_DOUBLE, .dst = &csv_interval, .lo = 0.0, .hi = 3600.0 },
        { .name = "--allow-unsteady", .kind = MS_OPT_FLAG, .dst = &allow_unsteady },
        { .name = "--early-stop", .kind = MS_OPT_FLAG, .dst = &early },
    };
    const int pr = ms_cli_parse("steersim turn", argc, argv, 1, opts, sizeof opts / sizeof opts[0], turn_help, NULL,
                                NULL);
    if (pr)
        return pr == MS_CLI_HELP ? 0 : pr;
    if (speed_given)
        o.speed_mps = speed_kmh / 3.6;
    if (period_given)
        o.steer_period_us = (uint32_t)lround(period_ms * 1000.0);
    o.model = model ? MS_MODEL_BICYCLE : MS_MODEL_NONLINEAR;
    o.early_stop = early != 0;
    if (o.window_start_s > o.duration_s - 1.0) {
        fprintf(stderr, "steersim turn: --window = %g is invalid (allowed: 0..duration - 1 = %g)\n",
                o.window_start_s, o.duration_s - 1.0);
        return 2;
    }
    if (o.ramp_s > o.duration_s) {
        fprintf(stderr, "steersim turn: --ramp = %g is invalid (allowed: 0..duration = %g)\n", o.ramp_s,
                o.duration_s);
        return 2;
    }
    /* the outputs are checked before the run: a path that cannot be written fails now */
    const char *const outs[2] = {csv, svg}, *const out_opt[2] = {"--csv", "--svg"};
    if (ms_cli_outputs_ok("steersim turn", outs, out_opt, 2))
        return 2;
    if (vehfile && ms_vehfile_load(vehfile, &vp, err, sizeof err) != 0) {
        fprintf(stderr, "steersim turn: --vehicle: %s\n", err);
        return 2;
    }
    if (tirfile) {
        if (ms_tirfile_load(tirfile, &vp.tire, err, sizeof err) != 0) {
            fprintf(stderr, "steersim turn: --tire: %s\n", err);
            return 2;
        }
        ms_vehicle_error ve;
        if (ms_vehicle_check(&vp, &ve) != MS_VEH_OK) {
            fprintf(stderr, "steersim turn: vehicle with this tire: %s: %s\n", ve.field ? ve.field : "?",
                    ms_vehicle_status_name(ve.code));
            return 2;
        }
    }

    int32_t mdeg[MS_MAX_WHEELS];
    if (ms_steercfg_from_args(angles, config, vp.n_axles, vp.n_axles == 4 ? ms_maxangles_original.thesis_mdeg : NULL,
                              mdeg, err, sizeof err) != 0) {
        fprintf(stderr, "steersim turn: %s\n", err);
        return 2;
    }

    ms_trace tr;
    ms_trace_sample *buf = NULL;
    if (csv || svg) {
        size_t cap = (size_t)(o.duration_s / (csv_interval > o.dt_s ? csv_interval : o.dt_s)) + 4;
        buf = malloc(cap * sizeof *buf);
        if (!buf) {
            fprintf(stderr, "steersim turn: out of memory for %zu trace samples\n", cap);
            return 1;
        }
        ms_trace_init(&tr, buf, cap, csv_interval, vp.n_axles);
    }
    ms_turn_result r;
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    if (ms_steercfg_for_vehicle(&vp, mdeg, &cfg, &cres) != MS_CFG_OK) {
        ms_steercfg_error_text(&cfg, &cres, err, sizeof err);
        fprintf(stderr, "steersim turn: %s: %s\n", config ? "--config" : "--angles", err);
        free(buf);
        return 2;
    }
    ms_turn_status st = ms_turn_run_local(&vp, &o, mdeg, (csv || svg) ? &tr : NULL, &r);
    if (st != MS_TURN_OK) {
        fprintf(stderr, "steersim turn: %s: %s%s%s\n", ms_turn_status_name(st), r.field ? r.field : "?",
                st == MS_TURN_E_MODEL ? ": " : "",
                st == MS_TURN_E_MODEL ? ms_vehicle_status_name(r.model_err.code) : "");
        free(buf);
        return st == MS_TURN_E_OPTS ? 2 : 1;
    }
    if (csv) {
        if (ms_trace_write_csv(&tr, csv, err, sizeof err) != 0) {
            fprintf(stderr, "steersim turn: --csv: %s\n", err);
            free(buf);
            return 1;
        }
        if (tr.dropped)
            fprintf(stderr, "steersim turn: warning: %zu trace samples did not fit\n", tr.dropped);
        fprintf(stderr, "steersim turn: wrote %zu samples to %s\n", tr.n, csv);
    }
    if (svg) {
        if (ms_plot_turn_svg(svg, &tr, &r, &vp, o.window_start_s, "steersim turn", err, sizeof err) != 0) {
            fprintf(stderr, "steersim turn: --svg: %s\n", err);
            free(buf);
            return 1;
        }
        fprintf(stderr, "steersim turn: wrote %s\n", svg);
    }
    free(buf);

    return ms_report_turn(stdout, "steersim turn", &o, &r, allow_unsteady != 0);
}
