/* steersim turn - the low-speed steady turn of METHOD.md section 3.
 *
 * Runs the in-process steering core (linear mapping, demand = cubic STEP to
 * full lock over the ramp) on the nonlinear or the bicycle model and prints
 * the turn's figures as key=value lines and a table.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_cfgfile.h"
#include "ms_plots.h"
#include "ms_report.h"
#include "ms_textfile.h"
#include "ms_tirfile.h"
#include "ms_turn.h"
#include "ms_vehfile.h"
#include "steersim.h"

static void turn_usage(FILE *f)
{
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

static int parse_num(const char *opt, const char *s, double lo, double hi, double *out)
{
    double v = 0.0;
    if (ms_text_number(s, &v) != 0 || v < lo || v > hi) {   /* decimal only, finite */
        fprintf(stderr, "steersim turn: %s = '%s' is invalid (allowed: a number in %g..%g)\n", opt, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int steersim_turn_main(int argc, char **argv)
{
    ms_turn_opts o;
    ms_turn_opts_default(&o);
    ms_vehicle_params vp = ms_vehicle_ref8x8;
    const char *angles = NULL, *config = NULL, *vehfile = NULL, *tirfile = NULL, *csv = NULL, *svg = NULL;
    double csv_interval = 0.05, v;
    int allow_unsteady = 0;
    char err[1024];

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            turn_usage(stdout);
            return 0;
        }
        if (!strcmp(a, "--allow-unsteady")) {
            allow_unsteady = 1;
            continue;
        }
        if (!strcmp(a, "--early-stop")) {
            o.early_stop = true;
            continue;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "steersim turn: unknown option or missing value: '%s' (see --help)\n", a);
            return 2;
        }
        const char *val = argv[++i];
        if (!strcmp(a, "--angles")) {
            angles = val;
        } else if (!strcmp(a, "--config")) {
            config = val;
        } else if (!strcmp(a, "--speed")) {
            if (parse_num(a, val, 1.8, 162.0, &v))
                return 2;
            o.speed_mps = v / 3.6;
        } else if (!strcmp(a, "--model")) {
            if (!strcmp(val, "nonlinear"))
                o.model = MS_MODEL_NONLINEAR;
            else if (!strcmp(val, "bicycle"))
                o.model = MS_MODEL_BICYCLE;
            else {
                fprintf(stderr, "steersim turn: --model = '%s' is invalid (allowed: nonlinear, bicycle)\n", val);
                return 2;
            }
        } else if (!strcmp(a, "--vehicle")) {
            vehfile = val;
        } else if (!strcmp(a, "--tire")) {
            tirfile = val;
        } else if (!strcmp(a, "--duration")) {
            if (parse_num(a, val, 1.0, 3600.0, &o.duration_s))
                return 2;
        } else if (!strcmp(a, "--window")) {
            if (parse_num(a, val, 0.0, 3600.0, &o.window_start_s))
                return 2;
        } else if (!strcmp(a, "--ramp")) {
            if (parse_num(a, val, 0.0, 3600.0, &o.ramp_s))
                return 2;
        } else if (!strcmp(a, "--dt")) {
            if (parse_num(a, val, 1e-5, 0.02, &o.dt_s))
                return 2;
        } else if (!strcmp(a, "--steer-period-ms")) {
            if (parse_num(a, val, 0.001, 1000.0, &v))
                return 2;
            o.steer_period_us = (uint32_t)lround(v * 1000.0);
        } else if (!strcmp(a, "--csv")) {
            csv = val;
        } else if (!strcmp(a, "--svg")) {
            svg = val;
        } else if (!strcmp(a, "--csv-interval")) {
            if (parse_num(a, val, 0.0, 3600.0, &csv_interval))
                return 2;
        } else {
            fprintf(stderr, "steersim turn: unknown option '%s' (see --help)\n", a);
            return 2;
        }
    }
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
    for (int k = 0; k < 2; k++)
        if (outs[k] && ms_atomic_check_target(outs[k], err, sizeof err) != 0) {
            fprintf(stderr, "steersim turn: %s: %s: %s\n", out_opt[k], outs[k], err);
            return 2;
        }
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

    const unsigned nw = 2u * vp.n_axles;
    int32_t mdeg[MS_MAX_WHEELS];
    if (angles && config) {
        fprintf(stderr, "steersim turn: give --angles or --config, not both\n");
        return 2;
    }
    if (angles) {
        double d[2 * MS_MAX_AXLES];
        const int got = ms_text_numbers(angles, d, (int)nw);   /* read whole, never cut */
        int bad = got < 0;
        for (int k = 0; k < got; k++)
            bad |= fabs(d[k]) > 60.0;
        unsigned n = 0;
        if (bad) {
            fprintf(stderr, "steersim turn: --angles = '%s' is invalid (allowed: %u comma-separated "
                    "angles in deg, |angle| <= 60, order L1..L%u,R1..R%u)\n", angles, nw, nw / 2, nw / 2);
            return 2;
        }
        for (; n < (unsigned)got; n++)
            mdeg[n] = (int32_t)lround(d[n] * 1000.0);
        if (n != nw) {
            fprintf(stderr, "steersim turn: --angles has %u values, the vehicle needs %u (L1..L%u,R1..R%u)\n",
                    n, nw, nw / 2, nw / 2);
            return 2;
        }
    } else if (config) {
        ms_maxangles ma;
        if (ms_cfgfile_load(config, &ma, err, sizeof err)) {
            fprintf(stderr, "steersim turn: --config: %s\n", err);
            return 2;
        }
        if (ma.n_axles != vp.n_axles) {
            fprintf(stderr, "steersim turn: --config %s has %u axles, the vehicle %u\n", config,
                    (unsigned)ma.n_axles, (unsigned)vp.n_axles);
            return 2;
        }
        memcpy(mdeg, ma.thesis_mdeg, nw * sizeof mdeg[0]);
    } else {
        if (vp.n_axles != 4) {
            fprintf(stderr, "steersim turn: the vehicle has %u axles: give --angles (%u values)\n",
                    (unsigned)vp.n_axles, nw);
            return 2;
        }
        memcpy(mdeg, ms_maxangles_original.thesis_mdeg, nw * sizeof mdeg[0]);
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
    if (ms_turn_steer_cfg(&vp, mdeg, &cfg, &cres) != MS_CFG_OK) {
        fprintf(stderr, "steersim turn: --angles: %s (%s)\n", ms_config_error_name(cres.code),
                cres.field ? cres.field : "?");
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
