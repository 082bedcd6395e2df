/* test_ga.c - the RNG, the GA engine, its operators, threads and checkpoints,
 * on cheap synthetic problems (a sphere, and a toy with the turning study's
 * "outer < inner on each axle" rule). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_ckpt.h"
#include "ms_textfile.h"
#include "ms_ga.h"
#include "ms_ga_pool.h"
#include "ms_rng.h"
#include "ms_test.h"

/* ---- problems ------------------------------------------------------------ */

#define NG 8
static double toy_lo[NG] = {-30, -15, 5, 20, -28, -13, 3, 18};
static double toy_hi[NG] = {-20, -5, 15, 30, -18, -3, 13, 28};
static double toy_grid[NG] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
static const uint32_t toy_cuts[3] = {2, 4, 6};

/* Sphere around a target inside the bounds; fitness -sum (x - t)^2, optionally
 * plus noise from the evaluation's own stream (proves per-index seeding). */
typedef struct {
    double target[NG];
    int noisy;
    int spin;   /* busy work varying with the index, so threads finish out of order */
} sphere_ctx;

static int sphere_eval(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    const sphere_ctx *c = ctx;
    double f = 0.0;
    for (int k = 0; k < NG; k++)
        f -= (g[k] - c->target[k]) * (g[k] - c->target[k]);
    if (c->noisy) {
        ms_rng r;
        ms_rng_seed(&r, seed);
        f += 1e-3 * ms_rng_normal(&r);
    }
    volatile double sink = 0.0;
    for (int i = 0; i < c->spin * (int)(seed % 7u); i++)
        sink += sqrt((double)i);
    (void)sink;
    out->fitness = f;
    out->violation = 0.0;
    return 0;
}

/* Outer (gene k+4) magnitude below inner (gene k): the turning study's rule. */
static void toy_repair(void *ctx, ms_rng *rng, double *g)
{
    (void)ctx;
    for (int k = 0; k < 4; k++) {
        if (fabs(g[k + 4]) < fabs(g[k]) - 1e-9)
            continue;
        /* redraw the outer gene among its grid points of smaller magnitude */
        const double mag_lo = fabs(toy_lo[k + 4]) < fabs(toy_hi[k + 4]) ? fabs(toy_lo[k + 4]) : fabs(toy_hi[k + 4]);
        const double mag_hi = fabs(g[k]) - 0.1;
        const double sign = toy_lo[k + 4] < 0 ? -1.0 : 1.0;
        const double n = floor((mag_hi - mag_lo) / 0.1 + 1e-9) + 1.0;
        const double m = mag_lo + 0.1 * (double)ms_rng_below(rng, (uint64_t)n);
        g[k + 4] = sign * round(m * 10.0) / 10.0;
    }
}

static sphere_ctx g_sphere;

static void toy_problem(ms_ga_problem *p, sphere_ctx *c)
{
    memset(p, 0, sizeof *p);
    p->n_genes = NG;
    p->lo = toy_lo;
    p->hi = toy_hi;
    p->grid = toy_grid;
    p->repair = toy_repair;
    p->eval = sphere_eval;
    p->cut_points = toy_cuts;
    p->n_cut_points = 3;
    p->station_stride = 4;
    p->ctx = c;
    for (int k = 0; k < 4; k++) {
        c->target[k] = 0.5 * (toy_lo[k] + toy_hi[k]) + (k % 2 ? 1.3 : -1.7);
        c->target[k + 4] = c->target[k] * 0.85;
    }
}

/* ---- helpers -------------------------------------------------------------- */

typedef struct {
    ms_ga ga;
    void *mem;
} run_t;

static int run_init(run_t *r, const ms_ga_settings *s, const ms_ga_problem *p, ms_ga_batch_fn b,
                    void *bctx)
{
    const size_t sz = ms_ga_mem_size(s, p);
    r->mem = malloc(sz);
    if (!r->mem)
        return -1;
    return ms_ga_init(&r->ga, s, p, b, bctx, r->mem, sz) == MS_GA_OK ? 0 : -1;
}

static ms_ga_termination run_to_end(run_t *r)
{
    ms_ga_termination t = r->ga.term;
    while (t == MS_GA_RUNNING)
        if (ms_ga_step(&r->ga, &t) != MS_GA_OK)
            return MS_GA_TERM_COUNT;
    return t;
}

static int same_state(const ms_ga *a, const ms_ga *b)
{
    const size_t P = a->set.pop, n = a->prob.n_genes;
    if (a->generation != b->generation || a->evaluations != b->evaluations || a->term != b->term)
        return 0;
    if (memcmp(a->genes, b->genes, P * n * sizeof(double)))
        return 0;
    if (memcmp(a->res, b->res, P * sizeof(ms_ga_eval)))
        return 0;
    if (memcmp(a->rng.s, b->rng.s, sizeof a->rng.s))
        return 0;
    for (uint32_t g = 0; g <= a->generation; g++)
        if (memcmp(&a->hist[g], &b->hist[g], sizeof a->hist[g]))
            return 0;
    return 1;
}

static void settings_plain(ms_ga_settings *s)
{
    ms_ga_settings_default(s);
    s->use_avg_target = false;
    s->use_best_target = false;
    s->stall_gen = 0;
    s->max_gen = 30;
    s->seed = 12345;
}

/* Every individual inside bounds, on the grid and satisfying the rule. */
static int population_valid(const ms_ga *ga, char *why, size_t len)
{
    for (uint32_t i = 0; i < ga->set.pop; i++) {
        const double *g = ms_ga_genes(ga, i);
        for (int k = 0; k < NG; k++) {
            if (g[k] < toy_lo[k] || g[k] > toy_hi[k]) {
                snprintf(why, len, "slot %u gene %d = %g outside [%g, %g]", i, k, g[k], toy_lo[k], toy_hi[k]);
                return 0;
            }
            if (fabs(g[k] * 10.0 - round(g[k] * 10.0)) > 1e-6) {
                snprintf(why, len, "slot %u gene %d = %.17g off the 0.1 grid", i, k, g[k]);
                return 0;
            }
        }
        for (int k = 0; k < 4; k++)
            if (!(fabs(g[k + 4]) < fabs(g[k]))) {
                snprintf(why, len, "slot %u axle %d outer %g not below inner %g", i, k + 1, g[k + 4], g[k]);
                return 0;
            }
        if (i > 0 && ga->res[i].fitness > ga->res[i - 1].fitness) {
            snprintf(why, len, "slot %u ranks below a worse slot", i);
            return 0;
        }
    }
    return 1;
}

/* ---- RNG ------------------------------------------------------------------ */

static void test_splitmix_reference(void)
{
    /* Published first outputs of SplitMix64 from state 0 (Vigna's splitmix64.c). */
    uint64_t x = 0;
    MS_CHECK(ms_splitmix64(&x) == 0xE220A8397B1DCDAFull);
    MS_CHECK(ms_splitmix64(&x) == 0x6E789E6AA1B965F4ull);
    MS_CHECK(ms_splitmix64(&x) == 0x06C45D188009454Full);
}

static void test_rng_distribution(void)
{
    ms_rng r;
    ms_rng_seed(&r, 42);
    const int N = 200000;
    double sum = 0, sum2 = 0, nsum = 0, nsum2 = 0;
    uint32_t hist[10] = {0};
    for (int i = 0; i < N; i++) {
        const double u = ms_rng_uniform(&r);
        MS_CHECK(u >= 0.0 && u < 1.0);
        sum += u;
        sum2 += u * u;
        const uint64_t b = ms_rng_below(&r, 10);
        MS_CHECK(b < 10);
        hist[b < 10 ? b : 0]++;
        const double z = ms_rng_normal(&r);
        nsum += z;
        nsum2 += z * z;
    }
    /* 6-sigma bands: a correct generator essentially never fails them. */
    MS_CHECK_NEAR(sum / N, 0.5, 6 * sqrt(1.0 / 12 / N));
    MS_CHECK_NEAR(sum2 / N - (sum / N) * (sum / N), 1.0 / 12, 0.002);
    MS_CHECK_NEAR(nsum / N, 0.0, 6 / sqrt((double)N));
    MS_CHECK_NEAR(nsum2 / N, 1.0, 0.02);
    for (int i = 0; i < 10; i++)
        MS_CHECK_NEAR(hist[i], N / 10.0, 6 * sqrt(N * 0.09));
    MS_CHECK_EQ_INT(ms_rng_below(&r, 1), 0);
}

static void test_rng_streams(void)
{
    ms_rng a, b;
    ms_rng_seed(&a, 7);
    ms_rng_seed(&b, 7);
    for (int i = 0; i < 100; i++)
        MS_CHECK(ms_rng_next(&a) == ms_rng_next(&b));
    ms_rng_seed(&b, 8);
    MS_CHECK(ms_rng_next(&a) != ms_rng_next(&b));
    /* Derived seeds: deterministic, and distinct over a grid of (generation, index). */
    MS_CHECK(ms_rng_derive(1, 2, 3) == ms_rng_derive(1, 2, 3));
    static uint64_t seen[64 * 64]; /* 32 KiB: off the stack; only seen[0..n) is read */
    int n = 0, dup = 0;
    for (uint64_t g = 0; g < 64; g++)
        for (uint64_t i = 0; i < 64; i++) {
            const uint64_t s = ms_rng_derive(99, g, i);
            for (int j = 0; j < n; j++)
                dup += seen[j] == s;
            seen[n++] = s;
        }
    MS_CHECK_EQ_INT(dup, 0);
    MS_CHECK(ms_rng_derive(1, 2, 3) != ms_rng_derive(1, 3, 2));
    MS_CHECK(ms_rng_derive(1, 2, 3) != ms_rng_derive(2, 2, 3));
}

/* ---- engine --------------------------------------------------------------- */

static void test_names_roundtrip(void)
{
    for (int i = 0; i < MS_GA_SEL_COUNT; i++) {
        ms_ga_selection v;
        MS_CHECK(ms_ga_selection_parse(ms_ga_selection_name((ms_ga_selection)i), &v) && (int)v == i);
    }
    for (int i = 0; i < MS_GA_PAIR_COUNT; i++) {
        ms_ga_pairing v;
        MS_CHECK(ms_ga_pairing_parse(ms_ga_pairing_name((ms_ga_pairing)i), &v) && (int)v == i);
    }
    for (int i = 0; i < MS_GA_MATE_COUNT; i++) {
        ms_ga_mating v;
        MS_CHECK(ms_ga_mating_parse(ms_ga_mating_name((ms_ga_mating)i), &v) && (int)v == i);
    }
    for (int i = 0; i < MS_GA_MUT_COUNT; i++) {
        ms_ga_mutation v;
        MS_CHECK(ms_ga_mutation_parse(ms_ga_mutation_name((ms_ga_mutation)i), &v) && (int)v == i);
    }
    ms_ga_selection v;
    MS_CHECK(!ms_ga_selection_parse("roulette-wheel-x", &v));
    MS_CHECK(!ms_ga_selection_parse(NULL, &v));
}

static void test_settings_checked(void)
{
    ms_ga_problem p;
    sphere_ctx c = {0};
    toy_problem(&p, &c);
    ms_ga_settings s;
    settings_plain(&s);
    const char *field = NULL;
    MS_CHECK(ms_ga_check(&s, &p, &field) == MS_GA_OK);
    s.pop = 3;
    MS_CHECK(ms_ga_check(&s, &p, &field) == MS_GA_E_SETTINGS && field && !strcmp(field, "pop"));
    settings_plain(&s);
    s.n_elite = 10;
    MS_CHECK(ms_ga_check(&s, &p, &field) == MS_GA_E_SETTINGS && !strcmp(field, "n_elite"));
    settings_plain(&s);
    s.mutation_rate = 9;
    MS_CHECK(ms_ga_check(&s, &p, &field) == MS_GA_E_SETTINGS && !strcmp(field, "mutation_rate"));
    settings_plain(&s);
    static const uint32_t bad_cuts[2] = {4, 2};
    p.cut_points = bad_cuts;
    p.n_cut_points = 2;
    MS_CHECK(ms_ga_check(&s, &p, &field) == MS_GA_E_PROBLEM && !strcmp(field, "cut_points"));
    /* memory too small is refused */
    toy_problem(&p, &c);
    ms_ga ga;
    double small[4];
    MS_CHECK(ms_ga_init(&ga, &s, &p, NULL, NULL, small, sizeof small) == MS_GA_E_MEMORY);
}

/* n = P + (P - 1) G, the elite never worsens, all rules hold, for every operator. */
static void test_every_operator_combination(void)
{
    ms_ga_problem p;
    toy_problem(&p, &g_sphere);
    int combos = 0;
    for (int sel = 0; sel < MS_GA_SEL_COUNT; sel++)
        for (int pr = 0; pr < MS_GA_PAIR_COUNT; pr++)
            for (int ma = 0; ma < MS_GA_MATE_COUNT; ma++)
                for (int mu = 0; mu < MS_GA_MUT_COUNT; mu++) {
                    ms_ga_settings s;
                    settings_plain(&s);
                    s.max_gen = 12;
                    s.pop = 10 + (uint32_t)(combos % 3); /* even and odd P */
                    s.selection = (ms_ga_selection)sel;
                    s.pairing = (ms_ga_pairing)pr;
                    s.mating = (ms_ga_mating)ma;
                    s.mutation = (ms_ga_mutation)mu;
                    s.seed = (uint64_t)combos + 1u;
                    run_t r;
                    if (run_init(&r, &s, &p, NULL, NULL)) {
                        MS_CHECK_MSG(0, "init failed");
                        continue;
                    }
                    MS_CHECK(ms_ga_start(&r.ga) == MS_GA_OK);
                    double prev = r.ga.res[0].fitness;
                    char why[200];
                    ms_ga_termination t = MS_GA_RUNNING;
                    while (t == MS_GA_RUNNING) {
                        if (ms_ga_step(&r.ga, &t) != MS_GA_OK)
                            break;
                        MS_CHECK_MSG(r.ga.res[0].fitness >= prev, "%s/%s/%s/%s: best worsened",
                                     ms_ga_selection_name(s.selection), ms_ga_pairing_name(s.pairing),
                                     ms_ga_mating_name(s.mating), ms_ga_mutation_name(s.mutation));
                        prev = r.ga.res[0].fitness;
                        if (!population_valid(&r.ga, why, sizeof why))
                            MS_CHECK_MSG(0, "%s/%s/%s/%s gen %u: %s", ms_ga_selection_name(s.selection),
                                         ms_ga_pairing_name(s.pairing), ms_ga_mating_name(s.mating),
                                         ms_ga_mutation_name(s.mutation), r.ga.generation, why);
                    }
                    MS_CHECK(t == MS_GA_TERM_MAX_GEN);
                    MS_CHECK_EQ_INT(r.ga.generation, 12);
                    MS_CHECK_EQ_INT(r.ga.evaluations, s.pop + (s.pop - 1u) * 12u);
                    MS_CHECK_EQ_INT(r.ga.hist[12].evaluations, r.ga.evaluations);
                    free(r.mem);
                    combos++;
                }
    MS_CHECK_EQ_INT(combos, MS_GA_SEL_COUNT * MS_GA_PAIR_COUNT * MS_GA_MATE_COUNT * MS_GA_MUT_COUNT);
}

/* With no mutation, single-point children are a prefix of one individual of the
 * previous generation and the suffix of another, cut at 2, 4 or 6 only; single
 * station children take each axle's (k, k+4) pair whole from some individual. */
static int is_cross(const ms_ga *prev_ga, const double *prev_genes, const double *child, int station)
{
    const uint32_t P = prev_ga->set.pop;
    if (!station) {
        static const int cuts[4] = {0, 2, 4, 6};
        for (int ci = 0; ci < 4; ci++)
            for (uint32_t a = 0; a < P; a++)
                for (uint32_t b = 0; b < P; b++) {
                    const double *A = prev_genes + (size_t)a * NG, *B = prev_genes + (size_t)b * NG;
                    if (!memcmp(child, A, (size_t)cuts[ci] * sizeof(double)) &&
                        !memcmp(child + cuts[ci], B + cuts[ci], (size_t)(NG - cuts[ci]) * sizeof(double)))
                        return 1;
                }
        return 0;
    }
    /* station: each axle pair from some individual, and at most one axle differs
     * from one common parent */
    for (uint32_t a = 0; a < P; a++) {
        int differ = 0, ok = 1;
        for (int k = 0; k < 4 && ok; k++) {
            const double *A = prev_genes + a * NG;
            if (child[k] == A[k] && child[k + 4] == A[k + 4])
                continue;
            differ++;
            int found = 0;
            for (uint32_t b = 0; b < P && !found; b++) {
                const double *B = prev_genes + b * NG;
                found = child[k] == B[k] && child[k + 4] == B[k + 4];
            }
            ok = found;
        }
        if (ok && differ <= 1)
            return 1;
    }
    return 0;
}

static void test_crossover_shapes(void)
{
    ms_ga_problem p;
    toy_problem(&p, &g_sphere);
    p.repair = NULL; /* repair could change genes; the shapes are what is tested */
    for (int station = 0; station < 2; station++) {
        ms_ga_settings s;
        settings_plain(&s);
        s.mutation_rate = 0;
        s.mating = station ? MS_GA_MATE_SINGLE_STATION : MS_GA_MATE_SINGLE_POINT;
        s.max_gen = 5;
        run_t r;
        if (run_init(&r, &s, &p, NULL, NULL))
            return;
        ms_ga_start(&r.ga);
        double prev[20 * NG];
        int bad = 0, changed = 0;
        ms_ga_termination t = MS_GA_RUNNING;
        while (t == MS_GA_RUNNING) {
            memcpy(prev, r.ga.genes, sizeof prev);
            ms_ga_step(&r.ga, &t);
            for (uint32_t i = 0; i < s.pop; i++) {
                const double *c = ms_ga_genes(&r.ga, i);
                bad += !is_cross(&r.ga, prev, c, station);
                int same = 0;
                for (uint32_t a = 0; a < s.pop; a++)
                    same |= !memcmp(c, prev + a * NG, sizeof(double) * NG);
                changed += !same;
            }
        }
        MS_CHECK_MSG(bad == 0, "%s: %d children not of the operator's shape", station ? "single-station" : "single-point", bad);
        MS_CHECK_MSG(changed > 0, "the operator never produced a new individual");
        free(r.mem);
    }
}

static void test_mutation_rate_counts_genes(void)
{
    /* fittest half + fittest pairing + single point on identical parents = copies;
     * so each non-elite differs from some parent in at most mutation_rate genes. */
    ms_ga_problem p;
    toy_problem(&p, &g_sphere);
    p.repair = NULL;
    for (uint32_t rate = 1; rate <= 3; rate++) {
        ms_ga_settings s;
        settings_plain(&s);
        s.mutation_rate = rate;
        s.mating = MS_GA_MATE_SINGLE_STATION;
        s.pairing = MS_GA_PAIR_FITTEST;
        s.max_gen = 1;
        run_t r;
        if (run_init(&r, &s, &p, NULL, NULL))
            return;
        ms_ga_start(&r.ga);
        double prev[20 * NG];
        memcpy(prev, r.ga.genes, sizeof prev);
        ms_ga_step(&r.ga, NULL);
        /* survivors: slot ranks differ, so compare against the closest previous individual */
        int worst = 0;
        for (uint32_t i = 0; i < s.pop; i++) {
            int best = NG + 1;
            for (uint32_t a = 0; a < s.pop; a++) {
                int d = 0;
                for (int k = 0; k < NG; k++)
                    d += ms_ga_genes(&r.ga, i)[k] != prev[(int)a * NG + k];
                best = d < best ? d : best;
            }
            worst = best > worst ? best : worst;
        }
        /* a single-station child can differ from either parent in one axle (2 genes) */
        MS_CHECK_MSG(worst <= (int)rate + 2, "rate %u: an individual changed in %d genes", rate, worst);
        free(r.mem);
    }
}

static void test_termination_reasons(void)
{
    ms_ga_problem p;
    toy_problem(&p, &g_sphere);
    ms_ga_settings s;
    run_t r;

    /* best >= target: a target any individual meets stops at generation 0 */
    settings_plain(&s);
    s.use_best_target = true;
    s.best_target = -1e9;
    if (run_init(&r, &s, &p, NULL, NULL) == 0) {
        ms_ga_start(&r.ga);
        MS_CHECK(r.ga.term == MS_GA_TERM_BEST_TARGET);
        MS_CHECK_EQ_INT(r.ga.evaluations, s.pop);
        free(r.mem);
    }
    /* average target reachable on the sphere after some generations */
    settings_plain(&s);
    s.max_gen = 200;
    s.use_avg_target = true;
    s.avg_target = -20.0;
    s.selection = MS_GA_SEL_TOURNAMENT;
    s.mating = MS_GA_MATE_SBX;
    s.mutation = MS_GA_MUT_POLYNOMIAL;
    if (run_init(&r, &s, &p, NULL, NULL) == 0) {
        ms_ga_start(&r.ga);
        const ms_ga_termination t = run_to_end(&r);
        MS_CHECK_MSG(t == MS_GA_TERM_AVG_TARGET, "got %s", ms_ga_termination_name(t));
        MS_CHECK(r.ga.hist[r.ga.generation].average >= -20.0);
        MS_CHECK(r.ga.generation > 0 && r.ga.hist[r.ga.generation - 1].average < -20.0);
        free(r.mem);
    }
    /* stall: a flat problem never improves, stops exactly after stall_gen */
    settings_plain(&s);
    s.max_gen = 100;
    s.stall_gen = 7;
    sphere_ctx flat = g_sphere;
    ms_ga_problem pf = p;
    pf.ctx = &flat;
    pf.n_genes = NG;
    /* the target far outside makes gains possible; use a constant instead: */
    static const double zero_lo[NG] = {0}, zero_hi[NG] = {0};
    pf.lo = zero_lo;
    pf.hi = zero_hi;
    pf.repair = NULL;
    if (run_init(&r, &s, &pf, NULL, NULL) == 0) {
        ms_ga_start(&r.ga);
        const ms_ga_termination t = run_to_end(&r);
        MS_CHECK_MSG(t == MS_GA_TERM_STALL, "got %s", ms_ga_termination_name(t));
        MS_CHECK_EQ_INT(r.ga.generation, 7);
        free(r.mem);
    }
    /* generation limit */
    settings_plain(&s);
    s.max_gen = 9;
    if (run_init(&r, &s, &p, NULL, NULL) == 0) {
        ms_ga_start(&r.ga);
        MS_CHECK(run_to_end(&r) == MS_GA_TERM_MAX_GEN);
        MS_CHECK_EQ_INT(r.ga.generation, 9);
        MS_CHECK_EQ_INT(r.ga.evaluations, 20 + 19 * 9);
        MS_CHECK(ms_ga_step(&r.ga, NULL) == MS_GA_E_STATE); /* no step after the end */
        free(r.mem);
    }
}

static void test_converges_on_sphere(void)
{
    ms_ga_problem p;
    toy_problem(&p, &g_sphere);
    struct {
        ms_ga_selection sel;
        ms_ga_pairing pair;
        ms_ga_mating mate;
        ms_ga_mutation mut;
        double need;
    } cases[] = {
        {MS_GA_SEL_FITTEST_HALF, MS_GA_PAIR_RANDOM, MS_GA_MATE_SINGLE_POINT, MS_GA_MUT_RESET, -3.0},
        {MS_GA_SEL_ROULETTE, MS_GA_PAIR_WEIGHTED, MS_GA_MATE_SINGLE_STATION, MS_GA_MUT_GAUSS, -3.0},
        {MS_GA_SEL_TOURNAMENT, MS_GA_PAIR_RANDOM, MS_GA_MATE_SBX, MS_GA_MUT_POLYNOMIAL, -0.5},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ms_ga_settings s;
        settings_plain(&s);
        s.max_gen = 150;
        s.pop = 30;
        s.selection = cases[c].sel;
        s.pairing = cases[c].pair;
        s.mating = cases[c].mate;
        s.mutation = cases[c].mut;
        run_t r;
        if (run_init(&r, &s, &p, NULL, NULL))
            return;
        ms_ga_start(&r.ga);
        const double first = r.ga.res[0].fitness;
        run_to_end(&r);
        /* random initial best is around -50 on this sphere */
        MS_CHECK_MSG(r.ga.res[0].fitness > cases[c].need && r.ga.res[0].fitness > first,
                     "case %zu: best %g (start %g)", c, r.ga.res[0].fitness, first);
        free(r.mem);
    }
}

/* Feasibility first: infeasible points (violation > 0) rank behind every feasible one. */
static int constrained_eval(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)ctx;
    (void)seed;
    /* maximise sum of genes subject to sum <= 5: optimum on the boundary */
    double sum = 0;
    for (int k = 0; k < 4; k++)
        sum += g[k];
    out->fitness = sum;
    out->violation = sum > 5.0 ? sum - 5.0 : 0.0;
    return 0;
}

static void test_feasibility_first(void)
{
    static const double lo[4] = {0, 0, 0, 0}, hi[4] = {10, 10, 10, 10};
    ms_ga_problem p = {0};
    p.n_genes = 4;
    p.lo = lo;
    p.hi = hi;
    p.eval = constrained_eval;
    ms_ga_settings s;
    settings_plain(&s);
    s.selection = MS_GA_SEL_TOURNAMENT;
    s.mating = MS_GA_MATE_SBX;
    s.mutation = MS_GA_MUT_POLYNOMIAL;
    s.max_gen = 60;
    run_t r;
    if (run_init(&r, &s, &p, NULL, NULL))
        return;
    ms_ga_start(&r.ga);
    run_to_end(&r);
    MS_CHECK(r.ga.res[0].violation == 0.0);
    MS_CHECK_MSG(r.ga.res[0].fitness > 4.5 && r.ga.res[0].fitness <= 5.0, "best %g", r.ga.res[0].fitness);
    /* ranking: feasible block first, then violation ascending */
    for (uint32_t i = 1; i < s.pop; i++) {
        const ms_ga_eval *a = &r.ga.res[i - 1], *b = &r.ga.res[i];
        MS_CHECK(a->violation < b->violation || (a->violation == b->violation && a->fitness >= b->fitness));
    }
    free(r.mem);
}

/* ---- determinism: threads, seeds ------------------------------------------ */

static void run_with_threads(uint32_t threads, uint64_t seed, sphere_ctx *c, run_t *r, int *ok)
{
    ms_ga_problem p;
    toy_problem(&p, c);
    ms_ga_settings s;
    settings_plain(&s);
    s.seed = seed;
    s.selection = MS_GA_SEL_ROULETTE;
    s.pairing = MS_GA_PAIR_WEIGHTED;
    s.mating = MS_GA_MATE_SINGLE_STATION;
    s.mutation = MS_GA_MUT_GAUSS;
    static ms_ga_pool pool;
    *ok = 0;
    if (threads > 0 && ms_ga_pool_start(&pool, threads))
        return;
    if (run_init(r, &s, &p, threads ? ms_ga_pool_batch : NULL, threads ? &pool : NULL) == 0 &&
        ms_ga_start(&r->ga) == MS_GA_OK && run_to_end(r) == MS_GA_TERM_MAX_GEN)
        *ok = 1;
    if (threads > 0)
        ms_ga_pool_stop(&pool);
}

static void test_same_seed_any_thread_count(void)
{
    sphere_ctx c;
    ms_ga_problem dummy;
    toy_problem(&dummy, &c);
    c.noisy = 1;   /* fitness depends on the evaluation's derived stream */
    c.spin = 2000; /* unequal work: threads finish out of order */
    run_t serial, one, two, four, other;
    int ok0, ok1, ok2, ok4, ok5;
    run_with_threads(0, 77, &c, &serial, &ok0);
    run_with_threads(1, 77, &c, &one, &ok1);
    run_with_threads(2, 77, &c, &two, &ok2);
    run_with_threads(4, 77, &c, &four, &ok4);
    run_with_threads(2, 78, &c, &other, &ok5);
    MS_CHECK(ok0 && ok1 && ok2 && ok4 && ok5);
    if (ok0 && ok1 && ok2 && ok4 && ok5) {
        MS_CHECK_MSG(same_state(&serial.ga, &one.ga), "serial vs 1 thread differ");
        MS_CHECK_MSG(same_state(&one.ga, &two.ga), "1 thread vs 2 threads differ");
        MS_CHECK_MSG(same_state(&one.ga, &four.ga), "1 thread vs 4 threads differ");
        MS_CHECK_MSG(!same_state(&two.ga, &other.ga), "another seed gave the same run");
    }
    free(serial.mem);
    free(one.mem);
    free(two.mem);
    free(four.mem);
    free(other.mem);
}

static int failing_eval(void *ctx, const double *g, uint64_t seed, ms_ga_eval *out)
{
    (void)ctx;
    (void)g;
    out->fitness = 0;
    out->violation = 0;
    return (seed % 5u) == 0 ? 3 : 0;
}

static void test_eval_error_reported(void)
{
    ms_ga_problem p;
    toy_problem(&p, &g_sphere);
    p.eval = failing_eval;
    ms_ga_settings s;
    settings_plain(&s);
    ms_ga_pool pool;
    if (ms_ga_pool_start(&pool, 2))
        return;
    run_t r;
    if (run_init(&r, &s, &p, ms_ga_pool_batch, &pool) == 0) {
        ms_ga_status st = ms_ga_start(&r.ga);
        ms_ga_termination t = MS_GA_RUNNING;
        for (int i = 0; i < 30 && st == MS_GA_OK && t == MS_GA_RUNNING; i++)
            st = ms_ga_step(&r.ga, &t);
        MS_CHECK(st == MS_GA_E_EVAL);
    }
    ms_ga_pool_stop(&pool);
    free(r.mem);
}

/* ---- checkpoints ---------------------------------------------------------- */

static void test_checkpoint_resume_bit_identical(void)
{
    char dir[] = "/tmp/ms_ga_ckptXXXXXX";
    if (!mkdtemp(dir)) {
        ms_test_skip("mkdtemp failed");
        return;
    }
    char path[256];
    snprintf(path, sizeof path, "%s/state.ckpt", dir);
    sphere_ctx c;
    ms_ga_problem p;
    toy_problem(&p, &c);
    c.noisy = 1;
    c.spin = 0;
    ms_ga_settings s;
    settings_plain(&s);
    s.selection = MS_GA_SEL_ROULETTE;
    s.mutation = MS_GA_MUT_GAUSS; /* the cached normal deviate must survive too */
    s.stall_gen = 25;
    run_t full, half, resumed;
    if (run_init(&full, &s, &p, NULL, NULL) || run_init(&half, &s, &p, NULL, NULL))
        return;
    ms_ga_start(&full.ga);
    run_to_end(&full);
    ms_ga_start(&half.ga);
    for (int i = 0; i < 13; i++)
        ms_ga_step(&half.ga, NULL);
    ms_ckpt_kv extra[2] = {{"bias", "0.7"}, {"note", "two words"}};
    MS_CHECK(ms_ckpt_write(path, &half.ga, "toy", extra, 2) == 0);
    ms_ckpt_header h;
    char err[300] = "";
    MS_CHECK_MSG(ms_ckpt_read_header(path, &h, err, sizeof err) == 0, "%s", err);
    MS_CHECK(!strcmp(h.problem, "toy"));
    MS_CHECK_EQ_INT(h.generation, 13);
    MS_CHECK(h.set.selection == s.selection && h.set.mutation == s.mutation && h.set.seed == s.seed);
    MS_CHECK(ms_ckpt_extra(&h, "bias") && !strcmp(ms_ckpt_extra(&h, "bias"), "0.7"));
    MS_CHECK(ms_ckpt_extra(&h, "note") && !strcmp(ms_ckpt_extra(&h, "note"), "two words"));
    if (run_init(&resumed, &h.set, &p, NULL, NULL) == 0) {
        MS_CHECK_MSG(ms_ckpt_read_state(path, &resumed.ga, err, sizeof err) == 0, "%s", err);
        MS_CHECK(same_state(&resumed.ga, &half.ga));
        run_to_end(&resumed);
        MS_CHECK_MSG(same_state(&resumed.ga, &full.ga), "resumed run differs from the uninterrupted one");
        free(resumed.mem);
    }
    /* damaged files are refused with a message */
    FILE *f = fopen(path, "r+");
    if (f) {
        fseek(f, 0, SEEK_END);
        long len = ftell(f);
        fclose(f);
        MS_CHECK(truncate(path, len / 2) == 0);
        run_t r2;
        if (run_init(&r2, &s, &p, NULL, NULL) == 0) {
            err[0] = '\0';
            MS_CHECK(ms_ckpt_read_state(path, &r2.ga, err, sizeof err) != 0 && err[0]);
            free(r2.mem);
        }
    }
    f = fopen(path, "w");
    if (f) {
        fputs("multisteer-ga-checkpoint 99\n", f);
        fclose(f);
        MS_CHECK(ms_ckpt_read_header(path, &h, err, sizeof err) != 0 && strstr(err, "version"));
    }
    unlink(path);
    rmdir(dir);
    free(full.mem);
    free(half.mem);
}

/* The checksum of the format, written here from its description in ms_ckpt.h
 * (FNV-1a 64 over every byte before the "end" line), so the tests can make an
 * edited file that passes it and reach the range checks behind it. */
static void reseal(char *text, size_t cap)
{
    char *end = strstr(text, "\nend ");
    if (!end)
        return;
    end++;
    uint64_t h = 1469598103934665603ull;
    for (const char *c = text; c < end; c++) {
        h ^= (unsigned char)*c;
        h *= 1099511628211ull;
    }
    snprintf(end, cap - (size_t)(end - text), "end %016llx\n", (unsigned long long)h);
}

/* text with the first line starting with `prefix` replaced by `repl` (NULL: removed). */
static char *edit_line(const char *text, const char *prefix, const char *repl)
{
    const size_t n = strlen(text), cap = n + (repl ? strlen(repl) : 0) + 64;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    const char *at = strstr(text, prefix);
    while (at && at != text && at[-1] != '\n')
        at = strstr(at + 1, prefix);
    if (!at) {
        memcpy(out, text, n + 1);
        return out;
    }
    const char *nl = strchr(at, '\n');
    size_t o = (size_t)(at - text);
    memcpy(out, text, o);
    if (repl)
        o += (size_t)snprintf(out + o, cap - o, "%s\n", repl);
    memcpy(out + o, nl + 1, strlen(nl + 1) + 1);
    reseal(out, cap);
    return out;
}

/* A checkpoint is never half-believed: a cut, a flipped byte or an edit is
 * refused; an edit that keeps the checksum right is caught by the range and
 * consistency checks (the cases of issue 13: a fitness of 1e300, an extra
 * without value, a NaN gene; and more); the caller may raise max_gen only. */
static void test_checkpoint_corruption_refused(void)
{
    char dir[] = "/tmp/ms_ga_ckcXXXXXX";
    if (!mkdtemp(dir)) {
        ms_test_skip("mkdtemp failed");
        return;
    }
    char path[256];
    snprintf(path, sizeof path, "%s/checkpoint.txt", dir);
    sphere_ctx c;
    ms_ga_problem p;
    toy_problem(&p, &c);
    ms_ga_settings s;
    settings_plain(&s);
    run_t r;
    if (run_init(&r, &s, &p, NULL, NULL))
        return;
    ms_ga_start(&r.ga);
    for (int i = 0; i < 5; i++)
        ms_ga_step(&r.ga, NULL);
    ms_ckpt_kv extra[1] = {{"bias", "0.5"}};
    MS_CHECK(ms_ckpt_write(path, &r.ga, "toy", extra, 1) == 0);
    char err[400];
    char *good = ms_read_text_file_max(path, MS_CKPT_MAX_BYTES, err, sizeof err);
    MS_CHECK_MSG(good != NULL, "%s", err);
    if (!good)
        return;
    MS_CHECK(strncmp(good, "multisteer-ga-checkpoint 2\n", 27) == 0);
    run_t q;
    MS_CHECK(run_init(&q, &s, &p, NULL, NULL) == 0);
    MS_CHECK_MSG(ms_ckpt_parse_state(good, "ck", &q.ga, err, sizeof err) == 0, "%s", err);
    MS_CHECK(same_state(&q.ga, &r.ga));
    /* the reseal helper itself reproduces the writer's checksum */
    {
        char *same = edit_line(good, "seed ", NULL);
        char *back = same ? edit_line(good, "nothing-matches", NULL) : NULL;
        MS_CHECK(back && !strcmp(back, good));
        free(same);
        free(back);
    }
    char line[512];
    const char *ind0 = strstr(good, "\nind 0 ") + 1;
    const char *nl0 = strchr(ind0, '\n');
    char ind0_line[2048];
    snprintf(ind0_line, sizeof ind0_line, "%.*s", (int)(nl0 - ind0), ind0);
    /* ind 0 with a new fitness or gene: words 2 (fitness) and 4 (gene 0) */
    char fit_1e300[2048], gene_nan[2048], gene_out[2048], gene_offgrid[2048], fit_plausible[2048], ind1_better[2048];
    {
        char w[80][64];
        int nw = 0;
        char tmp[2048];
        snprintf(tmp, sizeof tmp, "%s", ind0_line);
        char *save = NULL;
        for (char *t = strtok_r(tmp, " ", &save); t && nw < 80; t = strtok_r(NULL, " ", &save))
            snprintf(w[nw++], sizeof w[0], "%s", t);
        char *out[6] = {fit_1e300, gene_nan, gene_out, gene_offgrid, fit_plausible, ind1_better};
        const char *val[6] = {"0x1.7e43c8800759cp+996", "nan", "0x1p+10", NULL, "-0x1p-20", "0x1p+0"};
        char offgrid[64];
        snprintf(offgrid, sizeof offgrid, "%a", ms_ga_genes(&r.ga, 0)[0] + 1e-7);
        val[3] = offgrid;
        for (int v = 0; v < 6; v++) {
            size_t o = 0;
            for (int i = 0; i < nw; i++) {
                const char *word = w[i];
                if ((v == 0 || v == 4 || v == 5) && i == 2)
                    word = val[v];
                if (v == 5 && i == 1)
                    word = "1";   /* individual 1, fitter than individual 0 */
                if (v >= 1 && v <= 3 && i == 4)
                    word = val[v];
                o += (size_t)snprintf(out[v] + o, 2048 - o, "%s%s", i ? " " : "", word);
            }
        }
    }
    struct {
        const char *what, *prefix, *repl, *expect;
    } cases[] = {
        {"fitness 1e300", "ind 0 ", fit_1e300, "bad record 'ind'"},
        {"plausible fitness edit", "ind 0 ", fit_plausible, "do not match its population"},
        {"extra without value", "extra bias", "extra bias", "bad record 'extra'"},
        {"NaN gene", "ind 0 ", gene_nan, "gene 0 = nan"},
        {"gene outside the bounds", "ind 0 ", gene_out, "outside the problem's bounds"},
        {"gene off the grid", "ind 0 ", gene_offgrid, "off its grid"},
        {"record twice", "pop ", "pop 16\npop 16", "'pop' given twice"},
        {"record missing", "seed ", NULL, "'seed' missing"},
        {"unknown record", "seed ", "seed 1\nspeed 3", "bad record 'speed'"},
        {"evaluations edited", "evaluations ", "evaluations 7", "bad record 'evaluations'"},
        {"hex in a count", "pop ", "pop 0x10", "bad record 'pop'"},
        {"elite too large", "n_elite ", "n_elite 4000", "inconsistent header"},
        {"individual missing", "ind 3 ", NULL, "bad record 'ind'"},
        {"statistics missing", "hist 5 ", NULL, "incomplete state"},
        {"rank order broken", "ind 1 ", ind1_better, "not in rank order"},
        {"best_ever edited", "best_ever ", "best_ever 0x1p+0 0x0p+0", "best_ever"},
        {"rng zero", "rng ", "rng 0 0 0 0 0 0x0p+0", "bad record 'rng'"},
        {"problem name too long", "problem ", "problem toy-with-a-name-longer-than-thirty-one", "bad record 'problem'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *m = edit_line(good, cases[i].prefix, cases[i].repl);
        MS_CHECK(m != NULL);
        if (!m)
            continue;
        run_t t;
        if (run_init(&t, &s, &p, NULL, NULL) == 0) {
            err[0] = '\0';
            MS_CHECK_MSG(ms_ckpt_parse_state(m, "ck", &t.ga, err, sizeof err) == -1, "%s: accepted", cases[i].what);
            MS_CHECK_MSG(strstr(err, cases[i].expect) != NULL, "%s: '%s' lacks '%s'", cases[i].what, err,
                         cases[i].expect);
            free(t.mem);
        }
        free(m);
    }
    /* without resealing: any changed byte, a cut, an appended line */
    char *flip = strdup(good);
    if (flip) {
        char *g = strstr(flip, "\nind 2 ") + 8;
        *g = *g == '0' ? '1' : '0';
        MS_CHECK(ms_ckpt_parse_header(flip, "ck", &(ms_ckpt_header){0}, err, sizeof err) == -1);
        MS_CHECK_MSG(strstr(err, "checksum mismatch"), "%s", err);
        snprintf(flip, strlen(good) + 1, "%.*s", (int)(strlen(good) * 2 / 3), good);
        MS_CHECK(ms_ckpt_parse_header(flip, "ck", &(ms_ckpt_header){0}, err, sizeof err) == -1);
        MS_CHECK_MSG(strstr(err, "truncated"), "%s", err);
        free(flip);
    }
    char *v1 = strdup(good);
    if (v1) {
        v1[strlen("multisteer-ga-checkpoint ")] = '1';
        MS_CHECK(ms_ckpt_parse_header(v1, "ck", &(ms_ckpt_header){0}, err, sizeof err) == -1);
        MS_CHECK_MSG(strstr(err, "version 1") && strstr(err, "reads version 2"), "%s", err);
        free(v1);
    }
    /* the caller may raise max_gen (continue further), not lower it below the checkpoint */
    ms_ga_settings more = s, less = s;
    more.max_gen = s.max_gen + 50;
    less.max_gen = 4;
    run_t m1, m2;
    if (run_init(&m1, &more, &p, NULL, NULL) == 0) {
        MS_CHECK_MSG(ms_ckpt_parse_state(good, "ck", &m1.ga, err, sizeof err) == 0, "%s", err);
        free(m1.mem);
    }
    if (run_init(&m2, &less, &p, NULL, NULL) == 0) {
        MS_CHECK(ms_ckpt_parse_state(good, "ck", &m2.ga, err, sizeof err) == -1);
        free(m2.mem);
    }
    /* extras are read typed and range-checked: a bias of 7 is named, not misread */
    ms_ckpt_header h;
    char *b7 = edit_line(good, "extra bias", "extra bias 7");
    MS_CHECK(b7 && ms_ckpt_parse_header(b7, "ck", &h, err, sizeof err) == 0);
    double b1 = -1;
    uint64_t u = 0;
    MS_CHECK_EQ_INT(ms_ckpt_extra_number(&h, "bias", 0.0, 1.0, &b1, err, sizeof err), -1);
    MS_CHECK_MSG(strstr(err, "bias = '7'") && strstr(err, "0 .. 1"), "%s", err);
    MS_CHECK_EQ_INT(ms_ckpt_extra_number(&h, "absent", 0.0, 1.0, &b1, err, sizeof err), 1);
    MS_CHECK_EQ_INT(ms_ckpt_extra_uint(&h, "bias", 0, 10, &u, err, sizeof err), 0);
    MS_CHECK_EQ_INT(u, 7);
    free(b7);
    snprintf(line, sizeof line, "%s/missing.txt", dir);
    MS_CHECK(ms_ckpt_read_header(line, &h, err, sizeof err) == -1 && strstr(err, "missing.txt"));
    free(q.mem);
    free(r.mem);
    free(good);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    MS_RUN(test_splitmix_reference);
    MS_RUN(test_rng_distribution);
    MS_RUN(test_rng_streams);
    MS_RUN(test_names_roundtrip);
    MS_RUN(test_settings_checked);
    MS_RUN(test_every_operator_combination);
    MS_RUN(test_crossover_shapes);
    MS_RUN(test_mutation_rate_counts_genes);
    MS_RUN(test_termination_reasons);
    MS_RUN(test_converges_on_sphere);
    MS_RUN(test_feasibility_first);
    MS_RUN(test_same_seed_any_thread_count);
    MS_RUN(test_eval_error_reported);
    MS_RUN(test_checkpoint_resume_bit_identical);
    MS_RUN(test_checkpoint_corruption_refused);
    return ms_test_finish();
}
