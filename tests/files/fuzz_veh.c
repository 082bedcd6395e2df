/* fuzz_veh.c - libFuzzer target: the vehicle-file reader (sim/ms_vehfile).
 * Accepted files give a vehicle ms_vehicle_check accepts with every key in
 * the file's physical range (the optional [layout] keys too); refused ones a clean message. */
#include "fuzz_files.h"

#include "ms_textfile.h"
#include "ms_vehfile.h"

int ms_fuzz_veh(const uint8_t *data, size_t size)
{
    char *t = fuzz_text(data, size);
    if (!t)
        return 0;
    char err[1024] = "";
    int accepted = 0;
    if (ms_text_check_bytes(t, size, "fuzz.veh", err, sizeof err) == 0) {
        ms_vehicle_params p = ms_vehicle_ref8x8;
        err[0] = '\0';
        /* no base directory: a [tire] file resolves from the working directory */
        ms_veh_layout lay;
        if (ms_vehfile_parse_layout(t, "fuzz.veh", NULL, &p, &lay, err, sizeof err) == 0) {
            ms_vehicle_error ve;
            REQUIRE(ms_vehicle_check(&p, &ve) == MS_VEH_OK);
            for (int k = 0; k < MS_VEH_LAYOUT_KEYS; k++)   /* [layout]: each key given in 0 .. 10 m */
                REQUIRE(!lay.has[k] || (lay.value[k] >= 0.0 && lay.value[k] <= 10.0));
            accepted = 1;
            char key[64];
            for (size_t i = 1; i < ms_vehicle_param_count(p.n_axles); i++) {
                double v, lo, hi;
                REQUIRE(ms_vehicle_param_name(p.n_axles, i, key, sizeof key) == 0);
                REQUIRE(ms_vehicle_param_get(&p, key, &v) == 0);
                REQUIRE(ms_vehfile_range(key, &lo, &hi) == 0);
                REQUIRE(v >= lo && v <= hi);
            }
        } else {
            fuzz_message_ok(err, sizeof err);
        }
    }
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_veh)
