/* fuzz_files_replay.c - the committed corpus of every file-reader fuzz target
 * (tests/files/corpus/<reader>/) through its target, as an ordinary test (plain,
 * ASan/UBSan builds): one PASS per reader. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_files.h"
#include "ms_test.h"

static void replay(const char *reader, int (*target)(const uint8_t *, size_t), unsigned min_files)
{
    char dirpath[256];
    snprintf(dirpath, sizeof dirpath, "tests/files/corpus/%s", reader);
    DIR *d = opendir(dirpath);
    MS_CHECK_MSG(d != NULL, "cannot open %s (run from the repository root)", dirpath);
    if (!d)
        return;
    unsigned n = 0, accepted = 0;
    const struct dirent *e;
    static uint8_t buf[1 << 20];
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        char path[600];
        snprintf(path, sizeof path, "%s/%s", dirpath, e->d_name);
        FILE *f = fopen(path, "rb");
        if (!f)
            continue;
        const size_t len = fread(buf, 1, sizeof buf, f);
        const int too_big = !feof(f);
        fclose(f);
        MS_CHECK_MSG(!too_big, "%s: larger than the replay buffer", path);
        accepted += (unsigned)target(buf, len);   /* aborts on a violated property */
        n++;
    }
    closedir(d);
    MS_CHECK_MSG(n >= min_files, "only %u corpus files in %s", n, dirpath);
    /* the seeds reach both ends: some accepted (the parser's inside), some refused */
    MS_CHECK_MSG(accepted >= 1 && accepted < n, "%s: %u of %u seeds accepted", dirpath, accepted, n);
}

static void test_replay_veh(void) { replay("veh", ms_fuzz_veh, 4); }
static void test_replay_tir(void) { replay("tir", ms_fuzz_tir, 4); }
static void test_replay_cfg(void) { replay("cfg", ms_fuzz_cfg, 4); }
static void test_replay_ckpt(void) { replay("ckpt", ms_fuzz_ckpt, 4); }
static void test_replay_nodecfg(void) { replay("nodecfg", ms_fuzz_nodecfg, 4); }
static void test_replay_nsga2ckpt(void) { replay("nsga2ckpt", ms_fuzz_nsga2ckpt, 4); }
static void test_replay_frontchecks(void) { replay("frontchecks", ms_fuzz_frontchecks, 4); }
static void test_replay_sweepruns(void) { replay("sweepruns", ms_fuzz_sweepruns, 4); }
static void test_replay_sweepcsv(void) { replay("sweepcsv", ms_fuzz_sweepcsv, 4); }

int main(void)
{
    MS_RUN(test_replay_veh);
    MS_RUN(test_replay_tir);
    MS_RUN(test_replay_cfg);
    MS_RUN(test_replay_ckpt);
    MS_RUN(test_replay_nodecfg);
    MS_RUN(test_replay_nsga2ckpt);
    MS_RUN(test_replay_frontchecks);
    MS_RUN(test_replay_sweepruns);
    MS_RUN(test_replay_sweepcsv);
    return ms_test_finish();
}
