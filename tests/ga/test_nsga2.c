/* test_nsga2.c - NSGA-II (sim/ms_nsga2): dominance, sorting and crowding on hand-checked sets,
 * the exact 2-D hypervolume, the fronts of ZDT1 and ZDT2 against their known optima, the
 * survival invariants, constraints, and bit-identical runs for any thread count. */
#include <math.h>
#include <stdint.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_ga.h"
#include "ms_ga_pool.h"
#include "ms_nsga2.h"
#include "ms_nsga2_ckpt.h"
#include "ms_test.h"

/* ---- hand-checked sets ------------------------------------------------------------------ */

/* Seven 2-D points (minimised), drawn on paper:
 *   0 (1,5)  1 (2,3)  2 (4,1)      front 0: mutually non-dominated
 *   5 (2,3)  4 (5,2)               front 1: 5 is 1's twin (the earlier slot dominates), 4 by 2
 *   3 (3,4)                        front 2: dominated by 1 and by its twin 5
 *   6 (6,6)                        front 3: dominated by 3 (and everything)        */
static const double hand_obj[7 * 2] = {1, 5, 2, 3, 4, 1, 3, 4, 5, 2, 2, 3, 6, 6};
static const double hand_viol[7] = {0, 0, 0, 0, 0, 0, 0};

static void test_dominance_and_sort(void)
{
    MS_CHECK(ms_nsga2_dominates(hand_obj, hand_viol, 2, 1, 3));
    MS_CHECK(!ms_nsga2_dominates(hand_obj, hand_viol, 2, 3, 1));
    MS_CHECK(!ms_nsga2_dominates(hand_obj, hand_viol, 2, 0, 1) && !ms_nsga2_dominates(hand_obj, hand_viol, 2, 1, 0));
    MS_CHECK(ms_nsga2_dominates(hand_obj, hand_viol, 2, 1, 5));   /* twin: earlier slot */
    MS_CHECK(!ms_nsga2_dominates(hand_obj, hand_viol, 2, 5, 1));
    uint32_t rank[7], count[7], front[7];
    const uint32_t nf = ms_nsga2_sort(hand_obj, hand_viol, 7, 2, rank, count, front);
    static const uint32_t want[7] = {0, 0, 0, 2, 1, 1, 3};
    MS_CHECK_EQ_INT(nf, 4);
    for (int i = 0; i < 7; i++)
        MS_CHECK_MSG(rank[i] == want[i], "point %d: rank %u, want %u", i, rank[i], want[i]);
}

static void test_constrained_dominance(void)
{
    /* 0 feasible but poor, 1 infeasible (violation 2) but excellent, 2 infeasible (violation 1) */
    const double obj[3 * 2] = {10, 10, 0, 0, 5, 5};
    const double viol[3] = {0, 2, 1};
    MS_CHECK(ms_nsga2_dominates(obj, viol, 2, 0, 1));
    MS_CHECK(ms_nsga2_dominates(obj, viol, 2, 2, 1));
    MS_CHECK(!ms_nsga2_dominates(obj, viol, 2, 1, 2));
    uint32_t rank[3], count[3], front[3];
    MS_CHECK_EQ_INT(ms_nsga2_sort(obj, viol, 3, 2, rank, count, front), 3);
    MS_CHECK(rank[0] == 0 && rank[2] == 1 && rank[1] == 2);
}

static void test_crowding_hand(void)
{
    /* front (1,5) (2,3) (4,1) (3,2): by f1 the order 0,1,3,2, f1 range 3, f2 range 4.
     *   ends 0 and 2: inf
     *   1: (3 - 1)/3 + (5 - 2)/4 = 0.6667 + 0.75
     *   3: (4 - 2)/3 + (3 - 1)/4 = 0.6667 + 0.5 */
    const double obj[4 * 2] = {1, 5, 2, 3, 4, 1, 3, 2};
    const uint32_t idx[4] = {0, 1, 2, 3};
    double crowd[4];
    uint32_t order[4];
    ms_nsga2_crowding(obj, 2, idx, 4, crowd, order);
    MS_CHECK(isinf(crowd[0]) && isinf(crowd[2]));
    MS_CHECK_NEAR(crowd[1], 2.0 / 3.0 + 0.75, 1e-12);
    MS_CHECK_NEAR(crowd[3], 2.0 / 3.0 + 0.5, 1e-12);
    /* two members: both ends */
    ms_nsga2_crowding(obj, 2, idx, 2, crowd, order);
    MS_CHECK(isinf(crowd[0]) && isinf(crowd[1]));
}

static void test_hypervolume_exact(void)
{
    uint32_t order[8];
    /* staircase (1,3) (2,2) (3,1) against (4,4): 3*1 + 2*1 + 1*1 = 6 */
    const double x[6] = {3, 1, 2, 2.5, 5, 1}, y[6] = {1, 3, 2, 2.5, 0.5, 4};
    MS_CHECK_NEAR(ms_nsga2_hypervolume2(x, y, 3, 4, 4, order), 6.0, 1e-12);
    /* a dominated point (2.5,2.5), one beyond the reference in x (5,0.5), one on its y edge (1,4): nothing */
    MS_CHECK_NEAR(ms_nsga2_hypervolume2(x, y, 6, 4, 4, order), 6.0, 1e-12);
    const double xn[2] = {NAN, 1}, yn[2] = {0, 1};
    MS_CHECK_NEAR(ms_nsga2_hypervolume2(xn, yn, 2, 2, 2, order), 1.0, 1e-12);
    MS_CHECK_NEAR(ms_nsga2_hypervolume2(x, y, 0, 4, 4, order), 0.0, 0.0);
}

/* ---- ZDT1 / ZDT2 (Zitzler, Deb & Thiele 2000) ------------------------------------------- */

#define ZN 30
static double z_lo[ZN], z_hi[ZN];

typedef struct {
    int which; /* 1 or 2 */
} zdt_ctx;

static int zdt_eval(void *ctx, const double *x, uint64_t seed, double *obj, double *viol)
{
    (void)seed;
    const zdt_ctx *z = ctx;
    double s = 0.0;
    for (int i = 1; i < ZN; i++)
        s += x[i];
    const double g = 1.0 + 9.0 * s / (ZN - 1);
    const double r = x[0] / g;
    obj[0] = x[0];
    obj[1] = g * (z->which == 1 ? 1.0 - sqrt(r) : 1.0 - r * r);
    *viol = 0.0;
    return 0;
}

static int zdt_unused(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)ctx;
    (void)g;
    (void)seed;
    out->fitness = 0.0;
    out->violation = 0.0;
    return 0;
}

static void zdt_setup(ms_ga_problem *base, ms_nsga2_problem *p, zdt_ctx *z, ms_ga_settings *s)
{
    for (int i = 0; i < ZN; i++) {
        z_lo[i] = 0.0;
        z_hi[i] = 1.0;
    }
    *base = (ms_ga_problem){ .n_genes = ZN, .lo = z_lo, .hi = z_hi, .eval = zdt_unused };
    *p = (ms_nsga2_problem){ .base = base, .n_obj = 2, .eval = zdt_eval, .ctx = z };
    ms_ga_settings_default(s);
    s->pop = 100;
    s->max_gen = 250;
    s->mating = MS_GA_MATE_SBX;
    s->mutation = MS_GA_MUT_POLYNOMIAL;
    s->mutation_rate = 1;
    s->seed = 3;
}

/* Run to the end; the front's hypervolume against (1.1, 1.1), its largest distance above the
 * true front and its f1 span. */
static void zdt_run(int which, double *hv, double *gap, double *f1_lo, double *f1_hi, uint32_t *n_front)
{
    ms_ga_problem base;
    ms_nsga2_problem p;
    zdt_ctx z = { which };
    ms_ga_settings s;
    zdt_setup(&base, &p, &z, &s);
    const size_t sz = ms_nsga2_mem_size(&s, &p);
    void *mem = malloc(sz);
    ms_nsga2 a;
    MS_CHECK(mem && ms_nsga2_init(&a, &s, &p, NULL, NULL, mem, sz) == MS_NSGA2_OK);
    MS_CHECK(ms_nsga2_start(&a) == MS_NSGA2_OK);
    while (!ms_nsga2_done(&a))
        if (ms_nsga2_step(&a) != MS_NSGA2_OK)
            break;
    MS_CHECK_EQ_INT(a.evaluations, 100 + 100 * 250);
    MS_CHECK(ms_nsga2_step(&a) == MS_NSGA2_E_STATE);
    uint32_t idx[100], order[100];
    double fx[100], fy[100];
    const uint32_t m = ms_nsga2_front(&a, idx);
    *gap = 0.0;
    for (uint32_t k = 0; k < m; k++) {
        fx[k] = ms_nsga2_obj(&a, idx[k])[0];
        fy[k] = ms_nsga2_obj(&a, idx[k])[1];
        const double opt = which == 1 ? 1.0 - sqrt(fx[k]) : 1.0 - fx[k] * fx[k];
        if (fy[k] - opt > *gap)
            *gap = fy[k] - opt;
        if (k > 0)
            MS_CHECK_MSG(fx[k] > fx[k - 1] && fy[k] < fy[k - 1], "front not a strict staircase at %u", k);
    }
    *n_front = m;
    *f1_lo = m ? fx[0] : NAN;
    *f1_hi = m ? fx[m - 1] : NAN;
    *hv = ms_nsga2_hypervolume2(fx, fy, m, 1.1, 1.1, order);
    free(mem);
}

static void test_zdt1_front(void)
{
    /* optimum: f2 = 1 - sqrt(f1), f1 in [0, 1]; hypervolume against (1.1, 1.1) = 0.1 + 2/3 + 0.11 */
    const double hv_opt = 0.1 + 2.0 / 3.0 + 0.11;
    double hv, gap, lo, hi;
    uint32_t m;
    zdt_run(1, &hv, &gap, &lo, &hi, &m);
    printf("# zdt1: %u points, hypervolume %.5f of %.5f (%.2f %%), max gap %.4f, f1 %.4f .. %.4f\n", m, hv, hv_opt,
           100.0 * hv / hv_opt, gap, lo, hi);
    MS_CHECK_MSG(m == 100, "front of %u points (the whole population converges to it)", m);
    MS_CHECK_MSG(hv > 0.985 * hv_opt, "hypervolume %.5f, optimum %.5f", hv, hv_opt);
    MS_CHECK_MSG(gap < 0.02, "a front point %.4f above the true front", gap);
    MS_CHECK(lo < 0.01 && hi > 0.99);
}

static void test_zdt2_front(void)
{
    /* optimum: f2 = 1 - f1^2 (concave); hypervolume against (1.1, 1.1) = 0.1 + 1/3 + 0.11 */
    const double hv_opt = 0.1 + 1.0 / 3.0 + 0.11;
    double hv, gap, lo, hi;
    uint32_t m;
    zdt_run(2, &hv, &gap, &lo, &hi, &m);
    printf("# zdt2: %u points, hypervolume %.5f of %.5f (%.2f %%), max gap %.4f, f1 %.4f .. %.4f\n", m, hv, hv_opt,
           100.0 * hv / hv_opt, gap, lo, hi);
    MS_CHECK_MSG(m == 100, "front of %u points", m);
    MS_CHECK_MSG(hv > 0.985 * hv_opt, "hypervolume %.5f, optimum %.5f", hv, hv_opt);
    MS_CHECK_MSG(gap < 0.02, "a front point %.4f above the true front", gap);
    MS_CHECK(lo < 0.01 && hi > 0.99);
}

/* ---- survival invariants, constraints and determinism on a gridded problem -------------- */

/* Eight genes on a 0.1 grid with the turning study's outer-below-inner rule, two conflicting
 * objectives, a constraint (the sum of the first two genes must stay below -35) and slow,
 * unequal evaluations so threads finish out of order. */
#define NG 8
static double t_lo[NG] = {-30, -15, 5, 20, -28, -13, 3, 18};
static double t_hi[NG] = {-20, -5, 15, 30, -18, -3, 13, 28};
static double t_grid[NG] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
static const uint32_t t_cuts[3] = {2, 4, 6};

static void t_repair(void *ctx, ms_rng *rng, double *g)
{
    (void)ctx;
    for (int k = 0; k < 4; k++)
        if (!(fabs(g[k + 4]) < fabs(g[k]) - 1e-9)) {
            const double mag = fabs(g[k]) - 0.1 - 0.1 * (double)ms_rng_below(rng, 5);
            g[k + 4] = (g[k] < 0 ? -1.0 : 1.0) * (mag < 3.0 ? 3.0 : mag);
        }
}

static int t_eval(void *ctx, const double *g, uint64_t seed, double *obj, double *viol)
{
    (void)ctx;
    double a = 0.0, b = 0.0;
    for (int k = 0; k < NG; k++) {
        a += fabs(g[k]);
        b += (fabs(g[k]) - 10.0) * (fabs(g[k]) - 10.0);
    }
    obj[0] = -a;
    obj[1] = a * 0.1 + b * 0.01 + fabs(g[0] - g[4]);
    *viol = g[0] + g[1] < -35.0 ? 0.0 : g[0] + g[1] + 35.0;
    volatile double sink = 0.0;
    for (uint64_t i = 0; i < 2000u * (seed % 5u); i++)
        sink += sqrt((double)i);
    (void)sink;
    return 0;
}

static int t_unused(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)ctx;
    (void)g;
    (void)seed;
    (void)out;
    return 0;
}

static void t_setup(ms_ga_problem *base, ms_nsga2_problem *p, ms_ga_settings *s)
{
    *base = (ms_ga_problem){ .n_genes = NG, .lo = t_lo, .hi = t_hi, .grid = t_grid, .repair = t_repair,
                             .eval = t_unused, .cut_points = t_cuts, .n_cut_points = 3, .station_stride = 4 };
    *p = (ms_nsga2_problem){ .base = base, .n_obj = 2, .eval = t_eval };
    ms_ga_settings_default(s);
    s->pop = 24;
    s->max_gen = 30;
    s->seed = 9;
}

/* One run with `threads` threads (0 = the serial default); the final state's bytes into out. */
static size_t t_run(unsigned threads, ms_ga_mating mating, ms_ga_mutation mutation, unsigned char *out, size_t cap)
{
    ms_ga_problem base;
    ms_nsga2_problem p;
    ms_ga_settings s;
    t_setup(&base, &p, &s);
    s.mating = mating;
    s.mutation = mutation;
    const size_t sz = ms_nsga2_mem_size(&s, &p);
    void *mem = malloc(sz);
    ms_nsga2 a;
    ms_ga_pool pool;
    if (threads)
        MS_CHECK(ms_ga_pool_start(&pool, threads) == 0);
    MS_CHECK(mem && ms_nsga2_init(&a, &s, &p, threads ? ms_ga_pool_for : NULL, threads ? &pool : NULL, mem, sz) ==
                        MS_NSGA2_OK);
    MS_CHECK(ms_nsga2_start(&a) == MS_NSGA2_OK);
    while (!ms_nsga2_done(&a))
        MS_CHECK(ms_nsga2_step(&a) == MS_NSGA2_OK);
    if (threads)
        ms_ga_pool_stop(&pool);
    const uint32_t P = s.pop;
    size_t n = 0;
#define PUT(ptr, bytes) do { if (n + (bytes) <= cap) memcpy(out + n, ptr, bytes); n += (bytes); } while (0)
    PUT(a.genes, (size_t)P * NG * sizeof(double));
    PUT(a.obj, (size_t)P * 2 * sizeof(double));
    PUT(a.viol, P * sizeof(double));
    PUT(a.rank, P * sizeof(uint32_t));
    PUT(a.crowd, P * sizeof(double));
    PUT(&a.rng, sizeof a.rng.s);
#undef PUT
    /* invariants of the final population */
    for (uint32_t i = 0; i < P; i++) {
        const double *g = ms_nsga2_genes(&a, i);
        for (int k = 0; k < NG; k++) {
            MS_CHECK(g[k] >= t_lo[k] && g[k] <= t_hi[k]);
            MS_CHECK(fabs(g[k] * 10.0 - round(g[k] * 10.0)) < 1e-9);
        }
        for (int k = 0; k < 4; k++)
            MS_CHECK(fabs(g[k + 4]) < fabs(g[k]));
        if (i > 0)
            MS_CHECK_MSG(a.rank[i] > a.rank[i - 1] || (a.rank[i] == a.rank[i - 1] && a.crowd[i] <= a.crowd[i - 1]),
                         "slot %u out of survival order", i);
    }
    /* rank 0: no member dominates another, and none has a twin; rank r > 0: dominated by rank r - 1 */
    for (uint32_t i = 0; i < P; i++)
        for (uint32_t j = 0; j < P; j++) {
            if (i == j)
                continue;
            if (a.rank[i] == 0 && a.rank[j] == 0)
                MS_CHECK_MSG(!ms_nsga2_dominates(a.obj, a.viol, 2, i, j), "front members %u and %u", i, j);
        }
    for (uint32_t j = 0; j < P; j++) {
        if (a.rank[j] == 0)
            continue;
        int by = 0;
        for (uint32_t i = 0; i < P && !by; i++)
            by = i != j && a.rank[i] + 1u == a.rank[j] && ms_nsga2_dominates(a.obj, a.viol, 2, i, j);
        /* the merged population's rank of a survivor: its dominators survive too when they rank lower */
        MS_CHECK_MSG(by, "slot %u (rank %u) not dominated by any survivor of rank %u", j, a.rank[j], a.rank[j] - 1u);
    }
    uint32_t idx[24];
    const uint32_t m = ms_nsga2_front(&a, idx);
    MS_CHECK(m >= 1);
    for (uint32_t k = 0; k < m; k++)
        MS_CHECK(a.viol[idx[k]] == 0.0);
    free(mem);
    return n;
}

static void test_any_thread_count_bit_identical(void)
{
    static const ms_ga_mating mates[3] = {MS_GA_MATE_SINGLE_POINT, MS_GA_MATE_SINGLE_STATION, MS_GA_MATE_SBX};
    static const ms_ga_mutation muts[3] = {MS_GA_MUT_RESET, MS_GA_MUT_GAUSS, MS_GA_MUT_POLYNOMIAL};
    enum { CAP = 8192 };
    static unsigned char ref[CAP], got[CAP];
    for (int o = 0; o < 3; o++) {
        const size_t n = t_run(0, mates[o], muts[o], ref, CAP);
        MS_CHECK(n <= CAP);
        static const unsigned th[3] = {1, 2, 4};
        for (int t = 0; t < 3; t++) {
            memset(got, 0, sizeof got);
            MS_CHECK(t_run(th[t], mates[o], muts[o], got, CAP) == n);
            MS_CHECK_MSG(!memcmp(ref, got, n < CAP ? n : CAP), "%s/%s: %u threads differ from serial",
                         ms_ga_mating_name(mates[o]), ms_ga_mutation_name(muts[o]), th[t]);
        }
    }
}

/* Stop at generation 7, write a checkpoint, restore it into a fresh run and finish: the end state
 * equals an uninterrupted run's bit for bit; a damaged checkpoint is refused with its line. */
static void test_checkpoint_resume_bit_identical(void)
{
    ms_ga_problem base;
    ms_nsga2_problem p;
    ms_ga_settings s;
    t_setup(&base, &p, &s);
    s.max_gen = 15;
    const double ref[2] = {-50.0, 40.0};
    p.hv_ref = ref;
    const size_t sz = ms_nsga2_mem_size(&s, &p);
    void *m1 = malloc(sz), *m2 = malloc(sz), *m3 = malloc(sz);
    ms_nsga2 full, part, res;
    MS_CHECK(ms_nsga2_init(&full, &s, &p, NULL, NULL, m1, sz) == MS_NSGA2_OK && ms_nsga2_start(&full) == MS_NSGA2_OK);
    while (!ms_nsga2_done(&full))
        MS_CHECK(ms_nsga2_step(&full) == MS_NSGA2_OK);
    MS_CHECK(ms_nsga2_init(&part, &s, &p, NULL, NULL, m2, sz) == MS_NSGA2_OK && ms_nsga2_start(&part) == MS_NSGA2_OK);
    for (int g = 0; g < 7; g++)
        MS_CHECK(ms_nsga2_step(&part) == MS_NSGA2_OK);
    char path[] = "/tmp/ms_nsga2_ckpt_XXXXXX";
    const int fd = mkstemp(path);
    MS_CHECK(fd >= 0);
    close(fd);
    const ms_ckpt_kv extra[2] = {{"hv_ref", "-50,40"}, {"note", "two words"}};
    MS_CHECK(ms_nsga2_ckpt_write(path, &part, "toy", extra, 2) == 0);
    ms_nsga2_ckpt_header h;
    char err[512] = "";
    MS_CHECK_MSG(ms_nsga2_ckpt_read_header(path, &h, err, sizeof err) == 0, "%s", err);
    MS_CHECK(!strcmp(h.ga.problem, "toy") && h.ga.generation == 7 && h.ga.n_genes == NG && h.n_obj == 2);
    MS_CHECK(h.ga.set.pop == s.pop && h.ga.set.max_gen == s.max_gen && h.ga.set.seed == s.seed);
    MS_CHECK(ms_ckpt_extra(&h.ga, "note") && !strcmp(ms_ckpt_extra(&h.ga, "note"), "two words"));
    MS_CHECK(ms_nsga2_init(&res, &h.ga.set, &p, NULL, NULL, m3, sz) == MS_NSGA2_OK);
    MS_CHECK_MSG(ms_nsga2_ckpt_read_state(path, &res, err, sizeof err) == 0, "%s", err);
    while (!ms_nsga2_done(&res))
        MS_CHECK(ms_nsga2_step(&res) == MS_NSGA2_OK);
    const uint32_t P = s.pop;
    MS_CHECK(res.generation == full.generation && res.evaluations == full.evaluations);
    MS_CHECK(!memcmp(res.genes, full.genes, (size_t)P * NG * sizeof(double)));
    MS_CHECK(!memcmp(res.obj, full.obj, (size_t)P * 2 * sizeof(double)));
    MS_CHECK(!memcmp(res.crowd, full.crowd, P * sizeof(double)) && !memcmp(res.rank, full.rank, P * sizeof(uint32_t)));
    for (uint32_t g = 0; g <= s.max_gen; g++)
        MS_CHECK_MSG(res.hist[g].front_size == full.hist[g].front_size &&
                         res.hist[g].hypervolume == full.hist[g].hypervolume &&
                         res.hist[g].evaluations == full.hist[g].evaluations, "statistics of generation %u differ", g);
    MS_CHECK_MSG(full.hist[s.max_gen].hypervolume > 0.0 && full.hist[s.max_gen].front_size >= 1,
                 "final front %u points, hypervolume %g", full.hist[s.max_gen].front_size,
                 full.hist[s.max_gen].hypervolume);
    /* damage: the checksum is checked before any record (a cut file, a flipped byte, an old
     * version), and every record after it (a gene off its grid, rewritten with a valid checksum) */
    FILE *f = fopen(path, "r");
    static char text[65536], body[65536];
    const size_t len = f ? fread(text, 1, sizeof text - 1, f) : 0;
    if (f)
        fclose(f);
    text[len] = '\0';
    char *ind0 = strstr(text, "\nind 0 ");
    char *endl = strstr(text, "\nend ");
    MS_CHECK(ind0 != NULL && endl != NULL);
    struct { const char *what, *want; } cases[4] = {
        {"cut", "truncated"}, {"flipped byte", "checksum mismatch"}, {"version 1", "version 1"},
        {"off-grid (checksum valid)", "bad record 'ind'"}};
    for (int c = 0; c < 4 && ind0 && endl; c++) {
        f = fopen(path, "w");
        if (c == 0) {
            fwrite(text, 1, (size_t)(ind0 - text) + 1u, f);
        } else if (c == 1) {
            fwrite(text, 1, len, f);
            rewind(f);
            fseek(f, (long)(ind0 - text) + 7, SEEK_SET);
            fputc(ind0[7] == '0' ? '1' : '0', f);
        } else {
            /* the body changed, then its checksum recomputed: only the record checks can refuse it */
            size_t bl = 0;
            if (c == 2) {
                bl = (size_t)snprintf(body, sizeof body, "multisteer-nsga2-checkpoint 1%s",
                                      strchr(text, '\n'));
                bl = (size_t)(strstr(body, "\nend ") - body) + 1u;
            } else {
                /* the last gene of slot 0 (R4, bounds 18..28, grid 0.1) becomes 19.25 */
                char *eol = strchr(ind0 + 1, '\n'), *last = eol;
                while (last > ind0 && last[-1] != ' ')
                    last--;
                bl = (size_t)(last - text);
                memcpy(body, text, bl);
                bl += (size_t)snprintf(body + bl, sizeof body - bl, "0x1.34p+4");
                const size_t rest = (size_t)(endl + 1 - eol);
                memcpy(body + bl, eol, rest);
                bl += rest;
            }
            fwrite(body, 1, bl, f);
            fprintf(f, "end %016" PRIx64 "\n", ms_ckpt_fnv1a(MS_CKPT_FNV_START, body, bl));
        }
        fclose(f);
        ms_nsga2 bad;
        err[0] = '\0';
        const int r = ms_nsga2_init(&bad, &h.ga.set, &p, NULL, NULL, m3, sz) == MS_NSGA2_OK
                          ? ms_nsga2_ckpt_read_state(path, &bad, err, sizeof err) : 0;
        MS_CHECK_MSG(r == -1 && strstr(err, cases[c].want), "%s checkpoint: '%s' (want '%s')", cases[c].what, err,
                     cases[c].want);
    }
    remove(path);
    free(m1);
    free(m2);
    free(m3);
}

static void test_settings_checked(void)
{
    ms_ga_problem base;
    ms_nsga2_problem p;
    ms_ga_settings s;
    t_setup(&base, &p, &s);
    const char *field = NULL;
    MS_CHECK(ms_nsga2_check(&s, &p, &field) == MS_NSGA2_OK);
    s.pop = 25;
    MS_CHECK(ms_nsga2_check(&s, &p, &field) == MS_NSGA2_E_SETTINGS && !strcmp(field, "pop"));
    s.pop = 24;
    s.mutation_rate = 9;
    MS_CHECK(ms_nsga2_check(&s, &p, &field) == MS_NSGA2_E_SETTINGS && !strcmp(field, "mutation_rate"));
    s.mutation_rate = 1;
    p.n_obj = 5;
    MS_CHECK(ms_nsga2_check(&s, &p, &field) == MS_NSGA2_E_PROBLEM && !strcmp(field, "n_obj"));
    p.n_obj = 2;
    ms_nsga2 a;
    double small[4];
    MS_CHECK(ms_nsga2_init(&a, &s, &p, NULL, NULL, small, sizeof small) == MS_NSGA2_E_MEMORY);
}

int main(void)
{
    ms_test_run("nsga2_dominance_and_sort_hand_checked", test_dominance_and_sort);
    ms_test_run("nsga2_constrained_dominance", test_constrained_dominance);
    ms_test_run("nsga2_crowding_hand_checked", test_crowding_hand);
    ms_test_run("nsga2_hypervolume2_exact", test_hypervolume_exact);
    ms_test_run("nsga2_zdt1_front", test_zdt1_front);
    ms_test_run("nsga2_zdt2_front", test_zdt2_front);
    ms_test_run("nsga2_any_thread_count_bit_identical", test_any_thread_count_bit_identical);
    ms_test_run("nsga2_checkpoint_resume_bit_identical", test_checkpoint_resume_bit_identical);
    ms_test_run("nsga2_settings_checked", test_settings_checked);
    return ms_test_finish();
}
