/* steerd_loop.c - steerd's two loops over the node runner (targets/node):
 * a fixed period on absolute deadlines, or one step per demand frame with a
 * watchdog; the built-in stimulus of --can mem; the command log. */
#include <inttypes.h>
#include <stdio.h>

#include "ms_fxbridge.h"
#include "ms_proto.h"
#include "steerd.h"

void lat_record(steerd *d, uint64_t us)
{
    d->lat_hist[us > LAT_MAX_US ? LAT_MAX_US : us]++;
    d->lat_n++;
    if (us > d->lat_max)
        d->lat_max = us;
}

uint64_t now_us(const steerd *d)
{
    uint64_t t = 0;
    (void)ms_hal_now_us(&d->hal, &t);
    return t;
}

/* Built-in stimulus for --can mem: 10 km/h and a slow triangle of the demand. */
static void stim_send(steerd *d)
{
    ms_can_frame f;
    ms_msg_speed s = { true, 182044 /* 2.778 m/s */, d->stim_seq };
    if (ms_proto_encode_speed(&s, d->stim_sctr++, &f) == MS_PROTO_OK)
        (void)ms_hal_can_send(&d->stim, &f);
    int32_t ph = (int32_t)(d->stim_seq % 400u);
    int32_t tri = ph < 200 ? ph - 100 : 300 - ph;  /* -100..100 */
    ms_msg_demand m = { MS_DEMAND_FRACTION, MS_MAP_ACKERMANN, (ms_q29_t)(tri * (MS_Q29_ONE / 100)), d->stim_seq };
    if (ms_proto_encode_demand(&m, d->stim_dctr++, &f) == MS_PROTO_OK)
        (void)ms_hal_can_send(&d->stim, &f);
    d->stim_seq++;
    while (ms_hal_can_recv(&d->stim, &f) == MS_HAL_OK)
        d->stim_rx++;
}

/* ms_node_runner_sent_fn: one log line per wheel command sent. */
static void log_wheel(void *ctx, const ms_can_frame *f)
{
    steerd *d = ctx;
    const uint64_t t = d->step_t;
    uint8_t axle;
    ms_msg_wheel w;
    if (!d->log || ms_proto_decode_wheel(f, &axle, &w) != MS_PROTO_OK)
        return;
    fprintf(d->log, "step=%" PRIu64 " t_us=%" PRIu64 " seq=%u axle=%u counter=%u echo=%u left_raw=%ld right_raw=%ld "
                    "left_rad=%.9f right_rad=%.9f frame=%03X#",
            d->steps, t - d->t0_us, (unsigned)ms_node_demand(&d->run.node)->seq, (unsigned)axle + 1u,
            (unsigned)ms_e2e_counter_of(f->data), (unsigned)w.demand_counter,
            (long)(w.angle_rad[MS_LEFT] / 128), (long)(w.angle_rad[MS_RIGHT] / 128),
            ms_q29_to_double(w.angle_rad[MS_LEFT]), ms_q29_to_double(w.angle_rad[MS_RIGHT]),
            (unsigned)f->id);
    for (unsigned i = 0; i < f->len; i++)
        fprintf(d->log, "%02X", f->data[i]);
    fputc('\n', d->log);
}

/* One core step at time t and the transmission of its frames. */
/* One node step at time t and the transmission of its frames (the runner's). */
static void run_step(steerd *d, uint64_t t)
{
    d->step_t = t;
    (void)ms_node_runner_step(&d->run, &d->hal, t, d->log ? log_wheel : NULL, d);
    d->steps++;
}

static bool more_cycles(const steerd *d)
{
    return !g_stop && (d->opt.cycles == 0 || d->steps < d->opt.cycles);
}

void loop_period(steerd *d)
{
    uint64_t period = d->opt.period_us;
    uint64_t next = now_us(d) + period;
    while (more_cycles(d)) {
        (void)ms_hal_sleep_until_us(&d->hal, next);
        if (g_stop)
            break;
        uint64_t wake = now_us(d);
        if (wake < next)
            continue;  /* woken early by a signal that was not a stop */
        if (d->is_mem)
            stim_send(d);
        (void)ms_node_runner_receive(&d->run, &d->hal, wake, MAX_RX_PER_CYCLE, false);
        run_step(d, wake);
        uint64_t done = now_us(d);
        lat_record(d, done - next);
        next += period;
        if (done >= next) {
            /* Missed the next deadline: count it once and realign to the grid
             * instead of running a burst of late cycles. */
            d->overruns++;
            ms_node_note_overrun(&d->run.node);
            next += ((done - next) / period + 1u) * period;
        }
    }
}

void loop_rx(steerd *d)
{
    uint64_t period = d->opt.period_us;
    uint64_t timeout = ms_node_params(&d->run.node)->demand_timeout_us;
    uint64_t wd_next = now_us(d) + timeout + period;
    while (more_cycles(d)) {
        bool readable = true;
        if (d->is_mem)
            stim_send(d);
        if (ms_hal_can_wait(&d->hal, wd_next, &readable) != MS_HAL_OK)
            break;
        if (g_stop)
            break;
        uint64_t now = now_us(d);
        size_t budget = MAX_RX_PER_CYCLE;
        while (readable && budget > 0 && more_cycles(d)) {
            const ms_node_runner_rx rx = ms_node_runner_receive(&d->run, &d->hal, now, budget, true);
            budget -= rx.taken;
            if (!rx.demand)
                break;   /* nothing more to read (or the budget went on other frames) */
            /* Lockstep: each demand frame (used or rejected) gets exactly one step. */
            const uint64_t trx = rx.demand_rx_us;
            run_step(d, now_us(d));
            uint64_t done = now_us(d);
            lat_record(d, done - trx);
            if (done - trx > period) {
                d->overruns++;
                ms_node_note_overrun(&d->run.node);
            }
            wd_next = trx + timeout + period;
            now = done;
        }
        now = now_us(d);
        if (now >= wd_next && more_cycles(d)) {
            /* Silence beyond the demand timeout: step on our own every period,
             * the core sees the stale demand and holds the safe state. */
            run_step(d, now);
            d->watchdog_steps++;
            uint64_t done = now_us(d);
            lat_record(d, done - wd_next);
            wd_next += period;
            if (done >= wd_next) {
                d->overruns++;
                ms_node_note_overrun(&d->run.node);
                wd_next += ((done - wd_next) / period + 1u) * period;
            }
        }
    }
}

