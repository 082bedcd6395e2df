/* steerplant - the vehicle end of a HIL bench: the vehicle model on a CAN bus.
 *
 * It plays a maneuver (the steady turn or the lane change of METHOD.md) with
 * the same maneuver code as steersim, but its steering provider sends the
 * driver demand and the vehicle speed as CAN frames and takes the wheel angles
 * from the wheel-command frames a steering node (build/steerd) sends back.
 *
 * Modes:
 *   lockstep  every provider call sends speed + demand and waits for that
 *             step's answer (steerd --trigger rx runs one core step per demand
 *             frame and ends each step's burst with its status frame), so the
 *             closed loop over CAN is deterministic and runs as fast as the bus
 *             and the two processes allow.
 *   realtime  provider calls are paced by the wall clock (CLOCK_MONOTONIC);
 *             steerd runs on its own fixed period and the plant applies the
 *             latest wheel commands received.
 *   local     no bus: the in-process core with every value passed through the
 *             bus encoding (demand, speed and wheel-angle quantisation), i.e.
 *             what an ideal bus would give; lockstep must equal it exactly.
 *
 * Fault injection on the demand frames (speed frames too with --fault-speed):
 * a share of frames dropped, sent with a corrupted CRC, sent with a repeated
 * alive counter or with the counter skipped ahead; from a given time, every
 * frame delayed by a fixed time; silence (nothing sent) for a time.  After a
 * faulted frame the next one is always clean, so each injected fault maps to
 * exactly one E2E event at the receiver (see docs/hil.md for the expected counts).
 */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_aws.h"
#include "ms_cfgfile.h"
#include "ms_cli.h"
#include "ms_dlc.h"
#include "ms_report.h"
#include "ms_steer_provider.h"
#include "ms_steercfg.h"
#include "ms_tirfile.h"
#include "ms_turn.h"
#include "ms_vehfile.h"
#include "ms_vehicle.h"
#include "steerplant.h"

/* ---- command line ------------------------------------------------------- */

static void usage(FILE *o)
{
    fprintf(o,
        "usage: steerplant turn|dlc|slc [options]\n"
        "The vehicle model on a CAN bus: plays the maneuver, sends demand + speed frames,\n"
        "applies the wheel-command frames of the steering node (build/steerd).\n"
        "  --can IFNAME         SocketCAN interface (default vcan0; as steerd's --can)\n"
        "  --mode M             lockstep (default; steerd --trigger rx), realtime, local\n"
        "  --wait-ms N          lockstep: answer timeout per step, 1..60000 (default 2000)\n"
        "maneuver options (as steersim's):\n"
        "  --angles L1,..,Rn    maximum wheel angles, deg, thesis signs (default as steersim;\n"
        "                       give steerd the same configuration)\n"
        "  --config FILE        maximum wheel angles from a steering-configuration file\n"
        "                       (steeropt's best.cfg, sim/ms_cfgfile.h; as steersim and\n"
        "                       steerd --config); instead of --angles\n"
        "  --strategy NAME      local mode: the steering strategy (as steerd --strategy)\n"
        "  --node-config FILE   local mode: steerd's node settings (strategy, timeouts, angles);\n"
        "                       over CAN steerd steers: give it these instead\n"
        "  --speed KMH          target speed (turn default 10, lane change 80)\n"
        "  --duration S         simulated time (turn 50, lane change 20)\n"
        "  --window S           turn: analysis window start (default 25)\n"
        "  --allow-unsteady     turn: print the figures even when the window is not steady\n"
        "  --ramp S             turn: steering ramp time (default 10)\n"
        "  --params a1,..,d2    lane change: eq. 5.1 parameters (default: steersim's)\n"
        "  --start M            lane change: course start ahead of the initial CoG (default 42)\n"
        "  --dt S               model step\n"
        "  --vehicle FILE       vehicle file (default: the built-in reference 8x8)\n"
        "  --tire FILE          PAC2002 .tir file (overrides the vehicle file's)\n"
        "  --steer-period-ms MS steering period (default 10; steerd --period-us must match)\n"
        "faults (on the demand frames; --fault-speed also on the speed frames):\n"
        "  --drop-share P       drop a share P of the frames, 0..1\n"
        "  --corrupt-share P    send a share P with a corrupted CRC\n"
        "  --repeat-share P     send a share P with the previous alive counter\n"
        "  --skip-share P       send a share P with the counter skipped ahead by --skip-by\n"
        "  --skip-by K          counter jump of a skip, 2..15 (default 5: beyond steerd's max_delta)\n"
        "  --delay-at S --delay-ms D       realtime: from S s on, send every frame D ms late\n"
        "  --silence-at S --silence-ms D   send nothing for D ms from S s on\n"
        "  --seed N             fault plan seed (default 1); a faulted frame is always followed\n"
        "                       by a clean one, so each fault is one event at the receiver\n"
        "Prints the maneuver report of steersim (key=value) plus plant_* and inj_* lines.\n");
}

static void help(FILE *f, const void *ctx)
{
    (void)ctx;
    usage(f);
}

/* --params: 8 numbers (slc: 4 as well) into the lane-change parameters. */
typedef struct {
    bool single;
    double *lane;
    int *n_lane;
} params_dst;

static int opt_params(const char *prog, const char *opt, const char *v, void *dst)
{
    const params_dst *d = dst;
    double t[MS_LANE_N_PARAMS + 1];
    const int n = ms_cli_numbers(v, t, MS_LANE_N_PARAMS + 1);
    if (n != MS_LANE_N_PARAMS && !(d->single && n == 4))
        return ms_cli_bad_value(prog, opt, v, "8 comma-separated numbers a1,b1,c1,d1,a2,b2,c2,d2 (slc: 4)");
    for (int k = 0; k < MS_LANE_N_PARAMS; k++)
        d->lane[k] = k < n ? t[k] : 0.0;
    *d->n_lane = n;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) { usage(stderr); return 2; }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) { usage(stdout); return 0; }
    const char *cmd = argv[1];
    bool is_turn = !strcmp(cmd, "turn"), is_dlc = !strcmp(cmd, "dlc"), is_slc = !strcmp(cmd, "slc");
    if (!is_turn && !is_dlc && !is_slc)
    {
        fprintf(stderr, "steerplant: unknown command '%s' (allowed: turn, dlc, slc; see --help)\n", cmd);
        return 2;
    }

    static plant p;  /* large (delay queue); one per process */
    memset(&p, 0, sizeof p);
    p.mode = MODE_LOCKSTEP;
    p.wait_ms = 2000;
    p.flt.skip_by = 5;
    p.flt.seed = 1;
    const char *ifname = "vcan0";
    double speed_kmh = is_turn ? 10.0 : MS_DLC_SPEED_KMH, duration = -1, wstart = -1, ramp = -1;
    int32_t angles[2 * MS_MAX_AXLES];
    double start_m = -1, dt = -1, steer_period_ms = -1;
    const char *vehfile = NULL, *tirfile = NULL, *config = NULL, *angles_text = NULL;
    const char *strategy = NULL, *node_config = NULL;
    bool allow_unsteady = false;
    double lane[MS_LANE_N_PARAMS];
    int n_lane = 0;

    int mode = 0, fault_speed = 0, allow_unsteady_i = 0;
    unsigned wait_ms = p.wait_ms, skip_by = p.flt.skip_by, period_ms = 0;
    int period_given = 0;
    params_dst pd = { is_slc, lane, &n_lane };
    const ms_opt opts[] = {
        { .name = "--can", .kind = MS_OPT_STRING, .dst = &ifname },
        { .name = "--mode", .kind = MS_OPT_CHOICE, .dst = &mode, .allowed = "lockstep, realtime, local" },
        { .name = "--wait-ms", .kind = MS_OPT_UINT, .dst = &wait_ms, .ulo = 1, .uhi = 60000 },
        { .name = "--angles", .kind = MS_OPT_STRING, .dst = &angles_text },
        { .name = "--config", .kind = MS_OPT_STRING, .dst = &config },
        { .name = "--strategy", .kind = MS_OPT_STRING, .dst = &strategy },
        { .name = "--node-config", .kind = MS_OPT_STRING, .dst = &node_config },
        { .name = "--params", .kind = MS_OPT_CUSTOM, .dst = &pd, .parse = opt_params },
        { .name = "--speed", .kind = MS_OPT_DOUBLE, .dst = &speed_kmh, .lo = 1.8, .hi = 120, .allowed = "1.8 .. 120 km/h" },
        { .name = "--duration", .kind = MS_OPT_DOUBLE, .dst = &duration, .lo = 1e-3, .hi = 600, .allowed = "0.001 .. 600 s" },
        { .name = "--window", .kind = MS_OPT_DOUBLE, .dst = &wstart, .lo = 0, .hi = 600, .allowed = "0 .. 600 s" },
        { .name = "--ramp", .kind = MS_OPT_DOUBLE, .dst = &ramp, .lo = 0, .hi = 600, .allowed = "0 .. 600 s" },
        { .name = "--start", .kind = MS_OPT_DOUBLE, .dst = &start_m, .lo = 0, .hi = 1000, .allowed = "0 .. 1000 m" },
        { .name = "--vehicle", .kind = MS_OPT_STRING, .dst = &vehfile },
        { .name = "--tire", .kind = MS_OPT_STRING, .dst = &tirfile },
        { .name = "--steer-period-ms", .kind = MS_OPT_UINT, .dst = &period_ms, .ulo = 1, .uhi = 100,
          .allowed = "a whole number of ms in 1 .. 100 (give steerd the same --period-us)", .given = &period_given },
        { .name = "--dt", .kind = MS_OPT_DOUBLE, .dst = &dt, .lo = 1e-5, .hi = 0.01, .allowed = "1e-5 .. 0.01 s" },
        { .name = "--drop-share", .kind = MS_OPT_DOUBLE, .dst = &p.flt.drop_share, .lo = 0, .hi = 1 },
        { .name = "--corrupt-share", .kind = MS_OPT_DOUBLE, .dst = &p.flt.corrupt_share, .lo = 0, .hi = 1 },
        { .name = "--repeat-share", .kind = MS_OPT_DOUBLE, .dst = &p.flt.repeat_share, .lo = 0, .hi = 1 },
        { .name = "--skip-share", .kind = MS_OPT_DOUBLE, .dst = &p.flt.skip_share, .lo = 0, .hi = 1 },
        { .name = "--skip-by", .kind = MS_OPT_UINT, .dst = &skip_by, .ulo = 2, .uhi = 15 },
        { .name = "--delay-at", .kind = MS_OPT_DOUBLE, .dst = &p.flt.delay_at_s, .lo = 0, .hi = 3600 },
        { .name = "--delay-ms", .kind = MS_OPT_DOUBLE, .dst = &p.flt.delay_ms, .lo = 0, .hi = 2000 },
        { .name = "--silence-at", .kind = MS_OPT_DOUBLE, .dst = &p.flt.silence_at_s, .lo = 0, .hi = 3600 },
        { .name = "--silence-ms", .kind = MS_OPT_DOUBLE, .dst = &p.flt.silence_ms, .lo = 0, .hi = 600000 },
        { .name = "--seed", .kind = MS_OPT_U64, .dst = &p.flt.seed, .ulo = 0, .uhi = UINT64_MAX },
        { .name = "--fault-speed", .kind = MS_OPT_FLAG, .dst = &fault_speed },
        { .name = "--allow-unsteady", .kind = MS_OPT_FLAG, .dst = &allow_unsteady_i },
    };
    char prog[32];
    snprintf(prog, sizeof prog, "steerplant %s", cmd);
    const int pr = ms_cli_parse(prog, argc, argv, 2, opts, sizeof opts / sizeof opts[0], help, NULL, NULL);
    if (pr)
        return pr == MS_CLI_HELP ? 0 : pr;
    static const plant_mode modes[3] = { MODE_LOCKSTEP, MODE_REALTIME, MODE_LOCAL };
    p.mode = modes[mode];
    p.wait_ms = wait_ms;
    p.flt.skip_by = skip_by;
    p.flt.speed_too = fault_speed != 0;
    allow_unsteady = allow_unsteady_i != 0;
    steer_period_ms = period_given ? (double)period_ms : -1.0;
    double share = p.flt.drop_share + p.flt.corrupt_share + p.flt.repeat_share + p.flt.skip_share;
    if (share > 1.0) {
        fprintf(stderr, "steerplant: the fault shares add up to %.3f: allowed at most 1\n", share);
        return 2;
    }
    if (p.flt.delay_ms > 0 && p.mode != MODE_REALTIME) {
        fprintf(stderr, "steerplant: --delay-ms needs --mode realtime (a delay means nothing in lockstep)\n");
        return 2;
    }
    p.rng = p.flt.seed;

    static ms_vehicle_params vparams;
    vparams = ms_vehicle_ref8x8;
    char verr[256];
    if (vehfile && ms_vehfile_load(vehfile, &vparams, verr, sizeof verr) != 0) {
        fprintf(stderr, "steerplant: --vehicle: %s\n", verr);
        return 2;
    }
    if (tirfile && ms_tirfile_load(tirfile, &vparams.tire, verr, sizeof verr) != 0) {
        fprintf(stderr, "steerplant: --tire: %s\n", verr);
        return 2;
    }
    const ms_vehicle_params *vp = &vparams;
    p.n_axles = vp->n_axles;
    /* The steering configuration: only the local mode steers with it; over CAN
     * steerd has its own (give it the same --angles or --config). */
    char aerr[1800];
    if ((strategy || node_config) && p.mode != MODE_LOCAL) {
        fprintf(stderr, "steerplant: %s applies to --mode local only (over CAN steerd steers: give steerd the "
                        "strategy)\n", strategy ? "--strategy" : "--node-config");
        return 2;
    }
    ms_steer_params spar = ms_steer_params_default;
    bool file_angles = false;
    if (ms_aws_from_args(strategy, node_config, vp->n_axles, angles_text || config, &spar, angles, &file_angles, aerr,
                         sizeof aerr) != 0) {
        fprintf(stderr, "steerplant: %s\n", aerr);
        return 2;
    }
    const int32_t *dflt = vp->n_axles != 4 ? NULL : is_turn ? ms_maxangles_original.thesis_mdeg : ms_dlc_default_angles_mdeg;
    if (!file_angles && ms_steercfg_from_args(angles_text, config, vp->n_axles, dflt, angles, aerr, sizeof aerr) != 0) {
        fprintf(stderr, "steerplant: %s\n", aerr);
        return 2;
    }
    ms_steer_cfg cfg;
    ms_cfg_result cres;
    if (ms_steercfg_for_vehicle(vp, angles, &cfg, &cres) != MS_CFG_OK) {
        ms_steercfg_error_text(&cfg, &cres, aerr, sizeof aerr);
        fprintf(stderr, "steerplant: %s: %s\n", config ? "--config" : "--angles", aerr);
        return 2;
    }

    if (p.mode == MODE_LOCAL) {
        /* as steersim's in-process core (timeouts follow a long period) */
        ms_steer_init_result crc;
        (void)ms_steercfg_local_core_with(vp, angles,
                                          steer_period_ms > 0 ? (uint32_t)steer_period_ms * 1000u
                                                              : ms_steer_params_default.step_us,
                                          &spar, &cfg, &cres, &p.core, &crc);
        if (crc != MS_STEER_OK) {
            fprintf(stderr, "steerplant: the steering core rejected the configuration\n");
            return 2;
        }
    } else {
        if (plant_open_can(&p, ifname) != 0) {
            fprintf(stderr, "steerplant: %s\n", p.err);
            return 1;
        }
    }
    p.t0_us = mono_us() + 20000u;  /* a little head start for the first frame */
    uint64_t wall0 = mono_us();

    int rc;
    if (is_turn) {
        ms_turn_opts o;
        ms_turn_opts_default(&o);
        o.speed_mps = speed_kmh / 3.6;
        if (duration > 0) o.duration_s = duration;
        if (wstart >= 0) o.window_start_s = wstart;
        if (ramp >= 0) o.ramp_s = ramp;
        if (dt > 0) o.dt_s = dt;
        if (steer_period_ms > 0) o.steer_period_us = (uint32_t)steer_period_ms * 1000u;
        p.period_us = o.steer_period_us;
        ms_turn_result res;
        ms_turn_status st = ms_turn_run(vp, &o, plant_provider, &p, NULL, &res);
        if (st == MS_TURN_E_OPTS) {
            fprintf(stderr, "steerplant turn: %s (%s)\n", ms_turn_status_name(st), res.field ? res.field : "-");
            rc = 2;
        } else {
            if (st != MS_TURN_OK)
                fprintf(stderr, "steerplant turn: %s (%s)\n", ms_turn_status_name(st), res.field ? res.field : "-");
            rc = st == MS_TURN_OK ? ms_report_turn(stdout, "steerplant turn", &o, &res, allow_unsteady) : 1;
        }
    } else {
        ms_dlc_opts o;
        ms_dlc_opts_default(&o);
        o.single = is_slc;
        o.speed_mps = speed_kmh / 3.6;
        if (duration > 0) o.duration_s = duration;
        if (start_m >= 0) o.course_start_m = start_m;
        if (dt > 0) o.dt_s = dt;
        if (steer_period_ms > 0) o.steer_period_us = (uint32_t)steer_period_ms * 1000u;
        p.period_us = o.steer_period_us;
        ms_lane_params lp;
        if (n_lane) ms_lane_params_from_array(&lp, lane);
        else lp = is_slc ? ms_lane_params_example_single : ms_lane_params_example;  /* steersim's */
        ms_lane_check why;
        if (!ms_lane_params_validate(&lp, o.single, &why)) {
            fprintf(stderr, "steerplant %s: --params: %s: %s\n", cmd, ms_lane_param_name(why.param), why.rule);
            return 2;
        }
        ms_dlc_result res;
        ms_dlc_status st = ms_dlc_run(vp, &o, &lp, &cfg, plant_provider, &p, NULL, &res);
        if (st == MS_DLC_E_OPTS || st == MS_DLC_E_PARAMS || st == MS_DLC_E_CONFIG || st == MS_DLC_E_COURSE) {
            fprintf(stderr, "steerplant %s: %s: %s: %s\n", cmd, ms_dlc_status_name(st), res.field ? res.field : "-",
                    res.rule ? res.rule : "-");
            rc = 2;
        } else {
            if (st != MS_DLC_OK)
                fprintf(stderr, "steerplant %s: %s at t = %.3f s (figures below cover the part simulated)\n", cmd,
                        ms_dlc_status_name(st), res.simulated_s);
            ms_report_dlc(stdout, &o, &lp, &res);
            rc = st == MS_DLC_OK ? 0 : 1;
        }
    }
    if (p.err_rc) fprintf(stderr, "steerplant: %s\n", p.err);

    double wall_s = (double)(mono_us() - wall0) / 1e6;
    printf("\n");
    static const char *const mode_name[] = { "lockstep", "realtime", "local" };
    printf("plant_mode=%s\n", mode_name[p.mode]);
    if (p.mode == MODE_LOCAL)
        ms_aws_print(stdout, "plant_aws_", &spar);   /* over CAN the strategy is steerd's (its summary prints it) */
    printf("plant_provider_calls=%lu\n", (unsigned long)p.provider_calls);
    /* Wall time of the maneuver (model + bus round trips); a figure for make bench. */
    printf("plant_wall_s=%.3f\n", wall_s);
    printf("plant_steps_per_s=%.0f\n", wall_s > 0 ? p.provider_calls / wall_s : 0.0);
    printf("plant_answers=%lu\n", (unsigned long)p.answers);
    printf("plant_missed_answers=%lu\n", (unsigned long)p.missed_answers);
    printf("plant_answer_mismatch=%lu\n", (unsigned long)p.answer_mismatch);
    printf("plant_wheel_frames=%lu\n", (unsigned long)p.wheel_frames);
    printf("plant_status_frames=%lu\n", (unsigned long)p.status_frames);
    printf("plant_bad_frames=%lu\n", (unsigned long)p.bad_frames);
    printf("plant_safe_entries=%lu\n", (unsigned long)p.safe_entries);
    printf("plant_safe_exits=%lu\n", (unsigned long)p.safe_exits);
    printf("plant_final_state=%lu\n", (unsigned long)p.status_last_state);
    printf("plant_fault_bits_seen=0x%03lx\n", (unsigned long)p.fault_bits_seen);
    static const char *const sname[2] = { "demand", "speed" };
    for (int s = 0; s < 2; s++) {
        const inj_counts *c = &p.inj[s];
        printf("inj_%s_sent=%lu\n", sname[s], (unsigned long)c->sent);
        printf("inj_%s_dropped=%lu\n", sname[s], (unsigned long)c->dropped);
        printf("inj_%s_corrupted=%lu\n", sname[s], (unsigned long)c->corrupted);
        printf("inj_%s_repeated=%lu\n", sname[s], (unsigned long)c->repeated);
        printf("inj_%s_skipped=%lu\n", sname[s], (unsigned long)c->skipped);
        printf("inj_%s_delayed=%lu\n", sname[s], (unsigned long)c->delayed);
        printf("inj_%s_silent=%lu\n", sname[s], (unsigned long)c->silent);
        printf("inj_%s_gap_pending=%lu\n", sname[s], (unsigned long)c->gap_pending);
    }
    if (p.open) {
        /* Frames still held back by a delay are sent, so the receiver sees them all. */
        (void)plant_flush_due(&p, UINT64_MAX);
        ms_hal_errors he;
        if (ms_hal_can_get_errors(&p.hal, &he) == MS_HAL_OK) {
            printf("plant_hal_rx_frames=%lu\n", (unsigned long)he.rx_frames);
            printf("plant_hal_tx_frames=%lu\n", (unsigned long)he.tx_frames);
            printf("plant_hal_rx_overflow=%lu\n", (unsigned long)he.rx_overflow);
            printf("plant_hal_tx_retries=%lu\n", (unsigned long)he.tx_retries);
            printf("plant_hal_error_frames=%lu\n", (unsigned long)he.error_frames);
        }
        ms_linux_can_close(&p.can);
    }
    return rc;
}
