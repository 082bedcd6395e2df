/* steeropt_merge.c - `steeropt merge DIR1 .. DIRn --out DIR`: join the shards of one study
 * (`steeropt front --shard I/N`, `steeropt sweep --shard I/N`) into exactly what the unsharded run
 * writes and prints (docs/optimiser.md, "Scale-out"). */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "ms_shard.h"
#include "steeropt.h"

static const char merge_help[] =
    "usage: steeropt merge DIR1 DIR2 .. DIRn [--out DIR] [--html FILE] [--threads N] [--quiet]\n"
    "Join the n shards of one study, each the --out directory of `steeropt front --shard I/n ...` or\n"
    "`steeropt sweep --shard I/n ...` (any order, every I from 1 to n once, all with the same\n"
    "settings), into --out DIR (default build/steeropt-merge): the files and the report of the same\n"
    "study run in one piece, byte for byte (the lines that measure the machine aside: threads=,\n"
    "wall_s=).  The shards' directories are only read.\n"
    "  --out DIR            output directory\n"
    "  --html FILE          the front's report page (as steeropt front --html)\n"
    "  --threads N          threads for the report's simulations (default: the number of cores)\n"
    "  --quiet              no progress lines\n";

static void print_help(FILE *f, const void *ctx)
{
    (void)ctx;
    fputs(merge_help, f);
}

int cmd_merge(int argc, char **argv)
{
    const char *out = "build/steeropt-merge", *html = NULL;
    unsigned threads = 0;
    int quiet = 0;
    int first = 1;
    while (first < argc && argv[first][0] != '-')
        first++;
    const ms_opt opts[] = {
        {.name = "--out", .kind = MS_OPT_STRING, .dst = &out, .allowed = "a directory path"},
        {.name = "--html", .kind = MS_OPT_STRING, .dst = &html, .allowed = "an output file path"},
        {.name = "--threads", .kind = MS_OPT_UINT, .dst = &threads, .ulo = 1, .uhi = MS_GA_POOL_MAX_THREADS},
        {.name = "--quiet", .kind = MS_OPT_FLAG, .dst = &quiet},
    };
    const int r = ms_cli_parse("steeropt merge", argc, argv, first, opts, ARRAY_LEN(opts), print_help, NULL, NULL);
    if (r)
        return r == MS_CLI_HELP ? 0 : r;
    const uint32_t n = (uint32_t)(first - 1);
    if (n < 1 || n > MS_SHARD_MAX) {
        fprintf(stderr, "steeropt merge: no shard directories given (usage: steeropt merge DIR1 .. DIRn --out DIR)\n");
        return USAGE_ERR;
    }
    const char *const *dirs = (const char *const *)(argv + 1);
    char p1[1100], p2[1100];
    path_in(p1, sizeof p1, dirs[0], SWEEP_RUNS_FILE);
    path_in(p2, sizeof p2, dirs[0], FRONT_CKPT_FILE);
    for (uint32_t d = 0; d < n; d++)
        if (!strcmp(dirs[d], out)) {
            fprintf(stderr, "steeropt merge: --out %s is one of the shards (the merge writes elsewhere)\n", out);
            return USAGE_ERR;
        }
    if (access(p1, F_OK) == 0)
        return sweep_merge(dirs, n, out, threads, quiet);
    if (access(p2, F_OK) == 0)
        return front_merge(dirs, n, out, html, threads, quiet);
    fprintf(stderr, "steeropt merge: %s holds neither %s (a sweep shard) nor %s (a front shard)\n", dirs[0],
            SWEEP_RUNS_FILE, FRONT_CKPT_FILE);
    return USAGE_ERR;
}
