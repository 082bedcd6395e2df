/* fuzz_sweepcsv.c - libFuzzer target: the sweep.csv reader of steeropt front --sweep
 * (sim/ms_sweep_csv), against the turning problem of the built-in vehicle.  Accepted files give
 * 1..24 configurations, each b1 in 0..1 and every angle inside its Table 4.2 bounds on the
 * 0.1 deg grid. */
#include "fuzz_files.h"

#include <math.h>

#include "ms_prob_turn.h"
#include "ms_sweep_csv.h"
#include "ms_textfile.h"

#define MAX_ROWS 24u

int ms_fuzz_sweepcsv(const uint8_t *data, size_t size)
{
    size_t n = size;
    char *t = fuzz_input(data, size, 0, &n);
    if (!t)
        return 0;
    char err[1024] = "";
    int accepted = 0;
    static ms_prob_turn pt;
    static ms_ga_problem p;
    static int ready;
    if (!ready) {
        ms_turn_opts o;
        ms_turn_opts_default(&o);
        REQUIRE(ms_prob_turn_init(&pt, &ms_vehicle_ref8x8, &o, MS_TURN_FIT_BIASED, 0.5));
        ms_prob_turn_problem(&pt, &p);
        ready = 1;
    }
    ms_sweep_config cf[MAX_ROWS];
    uint32_t rows = 0;
    if (ms_text_check_bytes(t, n, "fuzz.csv", err, sizeof err) == 0) {
        err[0] = '\0';
        if (ms_sweep_csv_parse(t, "fuzz.csv", &p, cf, MAX_ROWS, &rows, err, sizeof err) == 0) {
            accepted = 1;
            REQUIRE(rows >= 1 && rows <= MAX_ROWS);
            for (uint32_t i = 0; i < rows; i++) {
                REQUIRE(cf[i].b1 >= 0.0 && cf[i].b1 <= 1.0);
                for (unsigned k = 0; k < 8; k++) {
                    const double g = cf[i].genes[k];
                    REQUIRE(g >= p.lo[k] - 1e-12 && g <= p.hi[k] + 1e-12);
                    REQUIRE(fabs(g / 0.1 - round(g / 0.1)) < 1e-6);
                }
            }
        } else {
            fuzz_message_ok(err, sizeof err);
        }
    }
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_sweepcsv)
