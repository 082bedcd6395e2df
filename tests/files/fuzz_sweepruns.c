/* fuzz_sweepruns.c - libFuzzer target: steeropt sweep's sweep_runs.txt reader (sim/ms_sweep_runs),
 * as steeropt merge reads it: the header alone, its settings, then the runs for that many biases.
 * Accepted settings are inside their ranges (population, 1..32 biases in 0..1, a vehicle named);
 * accepted runs are the shard's biases, each once, with finite figures and angles. */
#include "fuzz_files.h"

#include <math.h>

#include "ms_sweep_runs.h"
#include "ms_textfile.h"

int ms_fuzz_sweepruns(const uint8_t *data, size_t size)
{
    size_t n = size;
    char *t = fuzz_input(data, size, 0, &n);
    if (!t)
        return 0;
    char err[1024] = "";
    int accepted = 0;
    static char hdr[8192], hdr2[8192];
    static ms_sweep_settings st;
    ms_shard sh = { 0, 0 }, sh2 = { 0, 0 };
    ms_sweep_run runs[MS_SWEEP_MAX_BIASES];
    int done[MS_SWEEP_MAX_BIASES] = { 0 };
    if (ms_text_check_bytes(t, n, "fuzz.runs", err, sizeof err) != 0)
        goto out;
    err[0] = '\0';
    if (ms_sweep_runs_parse(t, "fuzz.runs", 1, hdr, sizeof hdr, &sh, 0, runs, done, err, sizeof err) != 0) {
        fuzz_message_ok(err, sizeof err);
        goto out;
    }
    REQUIRE(sh.index >= 1 && sh.index <= sh.count && strlen(hdr) < sizeof hdr);
    err[0] = '\0';
    if (ms_sweep_runs_settings(hdr, "fuzz.runs", &st, err, sizeof err) != 0) {
        fuzz_message_ok(err, sizeof err);
        goto out;
    }
    REQUIRE(st.n_biases >= 1 && st.n_biases <= MS_SWEEP_MAX_BIASES && st.vehicle[0]);
    REQUIRE(st.ga.pop >= 4 && st.ga.pop <= MS_GA_MAX_POP && st.seeds >= 1);
    for (int b = 0; b < st.n_biases; b++)
        REQUIRE(st.b1[b] >= 0.0 && st.b1[b] <= 1.0);
    err[0] = '\0';
    if (ms_sweep_runs_parse(t, "fuzz.runs", 0, hdr2, sizeof hdr2, &sh2, st.n_biases, runs, done, err, sizeof err) != 0) {
        fuzz_message_ok(err, sizeof err);
        goto out;
    }
    accepted = 1;
    REQUIRE(!strcmp(hdr, hdr2) && sh2.index == sh.index && sh2.count == sh.count);
    for (int b = 0; b < MS_SWEEP_MAX_BIASES; b++) {
        if (!done[b])
            continue;
        REQUIRE(b < st.n_biases && ms_shard_owns(&sh, (uint32_t)b));
        REQUIRE(isfinite(runs[b].radius_mm) && isfinite(runs[b].max_slip_deg) && !isnan(runs[b].fitness));
        REQUIRE(runs[b].dlc_passed == 0 || runs[b].dlc_passed == 1);
        for (int k = 0; k < 8; k++)
            REQUIRE(isfinite(runs[b].genes[k]));
    }
out:
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_sweepruns)
