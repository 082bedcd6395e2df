/* fuzz_tir.c - libFuzzer target: the PAC2002 .tir reader (sim/ms_tirfile).
 * Accepted files give a tire ms_tire_check accepts, every coefficient finite;
 * refused ones a clean message. */
#include "fuzz_files.h"

#include <math.h>

#include "ms_textfile.h"
#include "ms_tirfile.h"

int ms_fuzz_tir(const uint8_t *data, size_t size)
{
    char *t = fuzz_text(data, size);
    if (!t)
        return 0;
    char err[1024] = "";
    int accepted = 0;
    if (ms_text_check_bytes(t, size, "fuzz.tir", err, sizeof err) == 0) {
        ms_tire_params tp;
        err[0] = '\0';
        if (ms_tirfile_parse(t, "fuzz.tir", &tp, err, sizeof err) == 0) {
            const char *field = NULL;
            REQUIRE(ms_tire_check(&tp, &field) == MS_TIRE_OK);
            accepted = 1;
            for (size_t i = 0; i < ms_tire_param_count(); i++) {
                double v = NAN;
                REQUIRE(ms_tire_param_get(&tp, ms_tire_param_name(i), &v) == 0);
                REQUIRE(isfinite(v) && fabs(v) <= 1e9);
            }
        } else {
            fuzz_message_ok(err, sizeof err);
        }
    }
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_tir)
