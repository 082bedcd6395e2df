/* steerd_report.c - steerd's summary: key=value counters (frames, E2E,
 * steps, HAL, latency histogram, memory) and the human table. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ms_aws.h"
#include "steerd.h"

static uint64_t lat_quantile(const steerd *d, uint64_t num, uint64_t den)
{
    if (d->lat_n == 0)
        return 0;
    uint64_t rank = (d->lat_n * num + den - 1) / den;  /* nearest-rank */
    if (rank == 0)
        rank = 1;
    uint64_t acc = 0;
    for (uint32_t i = 0; i <= LAT_MAX_US; i++) {
        acc += d->lat_hist[i];
        if (acc >= rank)
            return i;
    }
    return LAT_MAX_US;
}

static long status_kb(const char *key)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (!f)
        return -1;
    char line[256];
    long v = -1;
    size_t n = strlen(key);
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, key, n) && line[n] == ':') {
            v = strtol(line + n + 1, NULL, 10);
            break;
        }
    fclose(f);
    return v;
}

static void print_e2e(const ms_node *n, bool speed)
{
    ms_node_counter c[MS_NODE_N_SIGNAL_COUNTERS];
    ms_node_signal_counters(n, speed, c);
    for (unsigned i = 0; i < MS_NODE_N_SIGNAL_COUNTERS; i++)
        printf("%s_%s=%u\n", speed ? "speed" : "demand", c[i].name, c[i].value);
}

void summary(steerd *d)
{
    const ms_node_counters *c = ms_node_counts(&d->run.node);
    ms_hal_errors e = { 0 };
    (void)ms_hal_can_get_errors(&d->hal, &e);
    static const uint32_t edges[] = { 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000 };
    uint64_t med = lat_quantile(d, 1, 2), p99 = lat_quantile(d, 99, 100);
    printf("can=%s\ntrigger=%s\nperiod_us=%u\n", d->opt.can, d->opt.trigger == TRIG_RX ? "rx" : "period",
           (unsigned)d->opt.period_us);
    ms_aws_print(stdout, "aws_", ms_node_params(&d->run.node));
    printf("rx_frames=%u\nrx_ignored=%u\ntx_frames=%" PRIu64 "\ntx_failed=%" PRIu64 "\n", c->rx_frames, c->rx_ignored,
           d->run.tx_sent, d->run.tx_failed);
    print_e2e(&d->run.node, false);
    print_e2e(&d->run.node, true);
    printf("steps=%" PRIu64 "\nsafe_steps=%u\nwatchdog_steps=%" PRIu64 "\noverruns=%" PRIu64 "\nencode_errors=%u\n",
           d->steps, c->safe_steps, d->watchdog_steps, d->overruns, c->encode_errors);
    printf("hal_rx_overflow=%u\nhal_tx_retries=%u\nhal_tx_dropped=%u\nhal_tx_timeout=%u\nhal_error_warning=%u\n"
           "hal_error_passive=%u\nhal_bus_off=%u\nhal_error_frames=%u\n",
           e.rx_overflow, e.tx_retries, e.tx_dropped, e.tx_timeout, e.error_warning, e.error_passive, e.bus_off,
           e.error_frames);
    if (d->run.have_can_state)
        printf("hal_can_state=%s\n", ms_can_state_name(d->run.can_state));
    printf("latency_samples=%" PRIu64 "\nlatency_median_us=%" PRIu64 "\nlatency_p99_us=%" PRIu64
           "\nlatency_max_us=%" PRIu64 "\n", d->lat_n, med, p99, d->lat_max);
    uint64_t lo = 0;
    uint64_t bins[sizeof edges / sizeof edges[0] + 1] = { 0 };
    for (uint32_t i = 0; i <= LAT_MAX_US; i++) {
        size_t b = 0;
        while (b < sizeof edges / sizeof edges[0] && i >= edges[b])
            b++;
        bins[b] += d->lat_hist[i];
    }
    for (size_t b = 0; b <= sizeof edges / sizeof edges[0]; b++) {
        if (b < sizeof edges / sizeof edges[0])
            printf("latency_hist_%" PRIu64 "_%u_us=%" PRIu64 "\n", lo, (unsigned)edges[b], bins[b]);
        else
            printf("latency_hist_%" PRIu64 "_inf_us=%" PRIu64 "\n", lo, bins[b]);
        if (b < sizeof edges / sizeof edges[0])
            lo = edges[b];
    }
    printf("rt_mlockall=%d\nrt_sched_fifo=%d\nrss_kb=%ld\nrss_peak_kb=%ld\n", d->rt_mlock, d->rt_fifo,
           status_kb("VmRSS"), status_kb("VmHWM"));
    if (d->is_mem)
        printf("stimulus_rx_frames=%" PRIu64 "\n", d->stim_rx);
    printf("\n  %-22s %12s %12s\n", "", "demand", "speed");
    const ms_e2e_counters *a = ms_node_demand_e2e(&d->run.node), *s = ms_node_speed_e2e(&d->run.node);
    printf("  %-22s %12u %12u\n  %-22s %12u %12u\n  %-22s %12u %12u\n  %-22s %12u %12u\n  %-22s %12u %12u\n"
           "  %-22s %12u %12u\n  %-22s %12u %12u\n",
           "accepted", c->demand_used, c->speed_used, "wrong CRC", a->wrong_crc, s->wrong_crc, "repeated", a->repeated, s->repeated,
           "lost (frames)", a->lost_frames, s->lost_frames, "wrong sequence", a->wrong_sequence, s->wrong_sequence,
           "out of range", c->demand_invalid, c->speed_invalid, "stale events", c->demand_stale_events,
           c->speed_stale_events);
    printf("  steps %" PRIu64 " (safe %u, watchdog %" PRIu64 "), overruns %" PRIu64 ", frames tx %" PRIu64
           " (failed %" PRIu64 "), latency median %" PRIu64 " us, p99 %" PRIu64 " us, max %" PRIu64 " us\n",
           d->steps, c->safe_steps, d->watchdog_steps, d->overruns, d->run.tx_sent, d->run.tx_failed, med, p99, d->lat_max);
}

