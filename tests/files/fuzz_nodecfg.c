/* fuzz_nodecfg.c - libFuzzer target: the steering node's settings reader
 * (sim/ms_nodecfg).  Accepted files give settings inside their documented
 * ranges, which the node itself accepts; refused ones a clean message and
 * nothing applied. */
#include "fuzz_files.h"

#include "ms_nodecfg.h"
#include "ms_textfile.h"

int ms_fuzz_nodecfg(const uint8_t *data, size_t size)
{
    char *t = fuzz_text(data, size);
    if (!t)
        return 0;
    char err[1600] = "";
    int accepted = 0;
    if (ms_text_check_bytes(t, size, "fuzz.node", err, sizeof err) == 0) {
        ms_steer_params p = ms_steer_params_default;
        ms_node_cfg c = ms_node_cfg_default;
        int32_t m[2 * MS_MAX_AXLES] = {0};
        bool had = false;
        err[0] = '\0';
        if (ms_nodecfg_parse(t, "fuzz.node", 4, &p, &c, m, &had, err, sizeof err) == 0) {
            REQUIRE(p.demand_timeout_us >= 1000 && p.demand_timeout_us <= 10000000);
            REQUIRE(p.speed_timeout_us >= 1000 && p.speed_timeout_us <= 10000000);
            REQUIRE(c.max_delta >= 1 && c.max_delta <= 15);
            REQUIRE(c.heartbeat_period_us >= 1000 && c.heartbeat_period_us <= 10000000);
            for (int k = 0; had && k < 8; k++)
                REQUIRE(m[k] >= -90000 && m[k] <= 90000);
            accepted = 1;
        } else {
            fuzz_message_ok(err, sizeof err);
            REQUIRE(!had && c.max_delta == ms_node_cfg_default.max_delta &&
                    p.demand_timeout_us == ms_steer_params_default.demand_timeout_us);
        }
    }
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_nodecfg)
