/* fuzz_frontchecks.c - libFuzzer target: steeropt front's front_checks.txt reader
 * (sim/ms_front_checks).
 *
 * An input starting with 'R' is resealed first (fuzz_resealed: the checksum the format prescribes),
 * so the fuzzer reaches the record checks behind it; any other input is read as it is (the checksum
 * and version gate).  The study: front hash 0123456789abcdef, budget 200, no margin, 8 points (the
 * corpus's files carry that front line).  An accepted file gives records inside the study (point,
 * budget, a pass only at cost 0, evaluations = GA + refinement, finite genes); read again as its own
 * shard's file, every record is that shard's. */
#include "fuzz_files.h"

#include <math.h>

#include "ms_front_checks.h"
#include "ms_textfile.h"

#define N_FRONT 8u

int ms_fuzz_frontchecks(const uint8_t *data, size_t size)
{
    size_t n = size;
    char *t = fuzz_input(data, size, 1, &n), *again = NULL;
    if (!t)
        return 0;
    char err[1024] = "";
    int accepted = 0;
    const ms_front_checks_study st = { 0x0123456789abcdefull, 200u, 0.0, N_FRONT };
    ms_front_check chk[N_FRONT];
    memset(chk, 0, sizeof chk);
    ms_shard sh = { 0, 0 };
    if (ms_text_check_bytes(t, n, "fuzz.checks", err, sizeof err) != 0)
        goto done;
    again = fuzz_copy(t, n);
    err[0] = '\0';
    if (ms_front_checks_parse(t, "fuzz.checks", &st, NULL, &sh, chk, err, sizeof err) != 0) {
        fuzz_message_ok(err, sizeof err);
        goto done;
    }
    accepted = 1;
    REQUIRE(sh.index >= 1 && sh.index <= sh.count && sh.count <= MS_SHARD_MAX);
    for (unsigned i = 0; i < N_FRONT; i++) {
        if (!chk[i].done)
            continue;
        const ms_dlc_search_result *r = &chk[i].r;
        REQUIRE(r->cost_mm >= 0.0 && isfinite(r->cost_mm) && isfinite(r->ga_cost_mm));
        REQUIRE(!r->passed || r->cost_mm == 0.0);
        REQUIRE(r->evaluations == r->ga_evaluations + r->polish_evaluations && r->evaluations <= st.dlc_budget);
        REQUIRE(r->refined || r->polish_evaluations == 0);
        for (unsigned k = 0; k < MS_DLC_GENES_MAX; k++)
            REQUIRE(isfinite(r->genes[k]));
    }
    /* as its own shard's file: every record that shard's, none twice */
    if (again) {
        ms_front_check mine[N_FRONT];
        memset(mine, 0, sizeof mine);
        ms_shard sh2;
        err[0] = '\0';
        if (ms_front_checks_parse(again, "fuzz.checks", &st, &sh, &sh2, mine, err, sizeof err) == 0) {
            REQUIRE(sh2.index == sh.index && sh2.count == sh.count);
            for (unsigned i = 0; i < N_FRONT; i++)
                REQUIRE(!mine[i].done || ms_shard_owns(&sh, i));
        } else {
            fuzz_message_ok(err, sizeof err);
        }
    }
done:
    free(again);
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_frontchecks)
