/* fuzz_nsga2ckpt.c - libFuzzer target: the NSGA-II checkpoint reader (sim/ms_nsga2_ckpt, steeropt
 * front's checkpoint.txt).
 *
 * An input starting with 'R' is resealed first (fuzz_resealed: the checksum the format
 * prescribes), so the fuzzer reaches the record checks behind the checksum; any other input is
 * read as it is (the checksum and version gate).  The problem: 8 genes in [-5, 5] on a 0.01 grid,
 * two objectives.  An accepted state has its genes inside the bounds and on the grid, no NaN,
 * violations >= 0, the population in survival order, the counters consistent, and the NSGA-II
 * runs on from it. */
#include "fuzz_files.h"

#include <math.h>

#include "ms_nsga2_ckpt.h"
#include "ms_textfile.h"

static const double lo[8] = {-5, -5, -5, -5, -5, -5, -5, -5};
static const double hi[8] = {5, 5, 5, 5, 5, 5, 5, 5};
static const double grid[8] = {0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01};

static int two(void *ctx, const double *g, uint64_t seed, double *obj, double *violation)
{
    (void)ctx;
    (void)seed;
    obj[0] = g[0] * g[0] + g[1] * g[1];
    obj[1] = (g[0] - 2.0) * (g[0] - 2.0) + g[2] * g[2];
    *violation = 0.0;
    return 0;
}

int ms_fuzz_nsga2ckpt(const uint8_t *data, size_t size)
{
    size_t n = size;
    char *t = fuzz_input(data, size, 1, &n);
    if (!t)
        return 0;
    char err[1024] = "";
    int accepted = 0;
    ms_nsga2_ckpt_header h;
    void *mem = NULL;
    if (ms_text_check_bytes(t, n, "fuzz.ckpt", err, sizeof err) != 0)
        goto done;
    err[0] = '\0';
    if (ms_nsga2_ckpt_parse_header(t, "fuzz.ckpt", &h, err, sizeof err) != 0) {
        fuzz_message_ok(err, sizeof err);
        goto done;
    }
    REQUIRE(h.ga.n_genes >= 1 && h.ga.n_genes <= MS_GA_MAX_GENES && h.ga.generation <= h.ga.set.max_gen);
    REQUIRE(h.ga.set.pop >= 4 && h.ga.set.pop <= MS_GA_MAX_POP && h.ga.set.pop % 2u == 0);
    REQUIRE(h.n_obj >= 1 && h.n_obj <= MS_NSGA2_MAX_OBJ);
    if (h.ga.n_genes != 8 || h.n_obj != 2 || h.ga.set.pop > 64 || h.ga.set.max_gen > 2000)
        goto done;   /* keep one input's memory and time small */
    ms_ga_problem base;
    memset(&base, 0, sizeof base);
    base.n_genes = 8;
    base.lo = lo;
    base.hi = hi;
    base.grid = grid;
    ms_nsga2_problem p = { &base, 2, two, NULL, NULL };
    const char *field = NULL;
    if (ms_nsga2_check(&h.ga.set, &p, &field) != MS_NSGA2_OK)
        goto done;
    const size_t sz = ms_nsga2_mem_size(&h.ga.set, &p);
    mem = malloc(sz);
    ms_nsga2 a;
    if (mem && ms_nsga2_init(&a, &h.ga.set, &p, NULL, NULL, mem, sz) == MS_NSGA2_OK) {
        err[0] = '\0';
        if (ms_nsga2_ckpt_parse_state(t, "fuzz.ckpt", &a, err, sizeof err) == 0) {
            const uint32_t P = a.set.pop;
            for (uint32_t i = 0; i < P; i++) {
                const double *g = ms_nsga2_genes(&a, i), *o = ms_nsga2_obj(&a, i);
                for (int k = 0; k < 8; k++)
                    REQUIRE(g[k] >= -5.0 && g[k] <= 5.0 && !isnan(g[k]));
                REQUIRE(!isnan(o[0]) && !isnan(o[1]) && a.viol[i] >= 0.0 && a.crowd[i] >= 0.0);
                REQUIRE(a.rank[i] < 2u * P);
                if (i > 0)
                    REQUIRE(a.rank[i - 1] <= a.rank[i]);
            }
            REQUIRE(a.evaluations == a.hist[a.generation].evaluations);
            accepted = 1;
            if (!ms_nsga2_done(&a))
                REQUIRE(ms_nsga2_step(&a) == MS_NSGA2_OK);
        } else {
            fuzz_message_ok(err, sizeof err);
        }
    }
done:
    free(mem);
    free(t);
    return accepted;
}

MS_FUZZ_ENTRY(ms_fuzz_nsga2ckpt)
