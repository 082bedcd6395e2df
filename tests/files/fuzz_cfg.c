/* fuzz_cfg.c - libFuzzer target: the steering-configuration reader
 * (sim/ms_cfgfile).  Accepted files give 1..MS_MAX_AXLES axles with every
 * angle within +-90 deg; refused ones a clean message. */
#include "fuzz_files.h"

#include "ms_cfgfile.h"
#include "ms_textfile.h"

int ms_fuzz_cfg(const uint8_t *data, size_t size)
{
    char *t = fuzz_text(data, size);
    if (!t)
        return 0;
    char err[1024] = "";
    int accepted = 0;
    if (ms_text_check_bytes(t, size, "fuzz.cfg", err, sizeof err) == 0) {
        ms_maxangles a;
        err[0] = '\0';
        if (ms_cfgfile_parse(t, "fuzz.cfg", &a, err, sizeof err) == 0) {
            REQUIRE(a.n_axles >= 1 && a.n_axles <= MS_MAX_AXLES);
            accepted = 1;
            for (int i = 0; i < 2 * a.n_axles; i++)
                REQUIRE(a.thesis_mdeg[i] >= -90000 && a.thesis_mdeg[i] <= 90000);
        } else {
            fuzz_message_ok(err, sizeof err);
        }
    }
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_cfg)
