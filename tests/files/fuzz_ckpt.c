/* fuzz_ckpt.c - libFuzzer target: the GA checkpoint reader (sim/ms_ckpt).
 *
 * An input starting with 'R' is resealed first: the rest, cut at its last
 * "end" line, gets the checksum the format prescribes (FNV-1a 64, written
 * here from ms_ckpt.h), so the fuzzer reaches the record checks behind the
 * checksum; any other input is read as it is (the checksum and version gate).
 * The problem is steeropt's synthetic sphere (8 genes in [-5, 5], 0.01 grid).
 * An accepted state has its genes inside the bounds and on the grid, its
 * population ranked, and the GA runs on from it. */
#include "fuzz_files.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>

#include "ms_ckpt.h"
#include "ms_textfile.h"

static const double lo[8] = {-5, -5, -5, -5, -5, -5, -5, -5};
static const double hi[8] = {5, 5, 5, 5, 5, 5, 5, 5};
static const double grid[8] = {0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01};

static int sphere(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)ctx;
    (void)seed;
    double f = 0.0;
    for (int k = 0; k < 8; k++)
        f -= (g[k] - 1.0 - 0.5 * k) * (g[k] - 1.0 - 0.5 * k);
    out->fitness = f;
    out->violation = 0.0;
    return 0;
}

int ms_fuzz_ckpt(const uint8_t *data, size_t size)
{
    size_t n = size;
    char *t = fuzz_input(data, size, 1, &n);
    if (!t)
        return 0;
    char err[1024] = "";
    int accepted = 0;
    ms_ckpt_header h;
    if (ms_text_check_bytes(t, n, "fuzz.ckpt", err, sizeof err) != 0)
        goto done;
    err[0] = '\0';
    if (ms_ckpt_parse_header(t, "fuzz.ckpt", &h, err, sizeof err) != 0) {
        fuzz_message_ok(err, sizeof err);
        goto done;
    }
    REQUIRE(h.n_genes >= 1 && h.n_genes <= MS_GA_MAX_GENES && h.generation <= h.set.max_gen);
    REQUIRE(h.set.pop >= 4 && h.set.pop <= MS_GA_MAX_POP && h.set.n_elite < h.set.pop / 2u);
    if (h.n_genes != 8 || h.set.pop > 64 || h.set.max_gen > 2000)
        goto done;   /* keep one input's memory and time small */
    ms_ga_problem p;
    memset(&p, 0, sizeof p);
    p.n_genes = 8;
    p.lo = lo;
    p.hi = hi;
    p.grid = grid;
    p.eval = sphere;
    const size_t sz = ms_ga_mem_size(&h.set, &p);
    void *mem = malloc(sz);
    ms_ga ga;
    if (mem && ms_ga_init(&ga, &h.set, &p, NULL, NULL, mem, sz) == MS_GA_OK) {
        err[0] = '\0';
        if (ms_ckpt_parse_state(t, "fuzz.ckpt", &ga, err, sizeof err) == 0) {
            for (uint32_t i = 0; i < ga.set.pop; i++) {
                const double *g = ms_ga_genes(&ga, i);
                for (int k = 0; k < 8; k++)
                    REQUIRE(g[k] >= -5.0 && g[k] <= 5.0);
                REQUIRE(!isnan(ga.res[i].fitness) && ga.res[i].violation >= 0.0);
                if (i > 0)
                    REQUIRE(ga.res[i - 1].violation <= ga.res[i].violation);
            }
            REQUIRE(ga.evaluations == ga.hist[ga.generation].evaluations);
            accepted = 1;
            ms_ga_termination term = ga.term;
            if (term == MS_GA_RUNNING)
                REQUIRE(ms_ga_step(&ga, &term) == MS_GA_OK);
        } else {
            fuzz_message_ok(err, sizeof err);
        }
    }
    free(mem);
done:
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_ckpt)
