/* ms_dlc_search.c - the bounded lane-change search (see ms_dlc_search.h). */
#include "ms_dlc_search.h"

#include <stdlib.h>
#include <string.h>

void ms_dlc_search_settings(ms_ga_settings *s, uint64_t seed)
{
    ms_ga_settings_default(s);
    /* METHOD.md 5: the basic GA, ending at a clean pass (fitness 0); no average target */
    s->use_avg_target = false;
    s->use_best_target = true;
    s->best_target = 0.0;
    s->seed = seed;
}

int ms_dlc_search(const ms_prob_dlc *d, const ms_ga_settings *s, uint32_t budget, ms_dlc_search_result *out)
{
    memset(out, 0, sizeof *out);
    if (budget < MS_DLC_SEARCH_MIN_BUDGET)
        return -1;
    ms_prob_dlc dd = *d; /* the problem's hooks point at their own struct */
    ms_ga_problem p;
    ms_prob_dlc_problem(&dd, &p);
    ms_ga_settings gs = *s;
    const uint32_t share = budget / MS_DLC_SEARCH_GA_SHARE, per_gen = gs.pop - gs.n_elite;
    const uint32_t gens = share > gs.pop ? (share - gs.pop) / per_gen : 0u;
    if (gens < 1u)
        return -1;
    if (gs.max_gen > gens)
        gs.max_gen = gens;
    if (ms_ga_check(&gs, &p, NULL) != MS_GA_OK)
        return -1;
    const size_t sz = ms_ga_mem_size(&gs, &p);
    void *mem = malloc(sz);
    ms_ga ga;
    if (!mem || ms_ga_init(&ga, &gs, &p, NULL, NULL, mem, sz) != MS_GA_OK || ms_ga_start(&ga) != MS_GA_OK) {
        free(mem);
        return -1;
    }
    ms_ga_termination term = ga.term;
    while (term == MS_GA_RUNNING)
        if (ms_ga_step(&ga, &term) != MS_GA_OK) {
            free(mem);
            return -1;
        }
    const uint32_t n = dd.n_genes;
    memcpy(out->genes, ms_ga_genes(&ga, 0), n * sizeof(double));
    out->ga_cost_mm = -ga.res[0].fitness;
    out->ga_generations = ga.generation;
    out->ga_evaluations = (uint32_t)ga.evaluations;
    out->ga_term = term;
    out->cost_mm = out->ga_cost_mm;
    bool enough = ga.res[0].violation == 0.0 && ga.res[0].fitness >= 0.0;
    free(mem);
    if (enough && dd.margin_mm > 0.0) {
        /* a clean pass, but with the margin asked for? (as steeropt dlc decides) */
        ms_dlc_result r;
        const bool ok = ms_prob_dlc_simulate(&dd, out->genes, NULL, &r) == MS_DLC_OK;
        enough = ok && r.cost.have_clearance && r.cost.min_clearance_mm >= dd.margin_mm;
    }
    out->evaluations = out->ga_evaluations;
    if (!enough) {
        double start[MS_DLC_GENES_MAX], cost;
        memcpy(start, out->genes, n * sizeof(double));
        const uint32_t left = budget - out->ga_evaluations;
        out->polish_evaluations = ms_prob_dlc_polish(&dd, start, left, out->genes, &cost);
        out->cost_mm = cost;
        out->refined = true;
        out->evaluations += out->polish_evaluations;
    }
    out->passed = out->cost_mm <= 0.0;
    return 0;
}
