/* ms_dlc_search.c - the bounded lane-change search (see ms_dlc_search.h). */
#include "ms_dlc_search.h"

#include <math.h>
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
    double ga_best[MS_DLC_GENES_MAX];
    memcpy(ga_best, ms_ga_genes(&ga, 0), n * sizeof(double));
    out->ga_cost_mm = -ga.res[0].fitness;
    out->ga_generations = ga.generation;
    out->ga_evaluations = (uint32_t)ga.evaluations;
    out->ga_term = term;
    const double ga_fitness = ga.res[0].violation == 0.0 ? ga.res[0].fitness : -INFINITY;
    free(mem);
    /* the pass is the replay's of the genes as saved (ms_prob_dlc_conclude); a GA pass's replay is the
     * run the report shows, not one of the search's evaluations, but when it fails the refinement
     * gets the budget less that replay */
    const uint32_t left = budget - out->ga_evaluations - (ga_fitness >= 0.0 ? 1u : 0u);
    ms_dlc_replay rep;
    bool refined;
    out->polish_evaluations = ms_prob_dlc_conclude(&dd, ga_best, ga_fitness, left, &rep, &refined);
    out->refined = refined;
    memcpy(out->genes, rep.genes, n * sizeof(double));
    out->cost_mm = rep.res.cost_mm;
    out->passed = rep.passed;
    out->evaluations = out->ga_evaluations + out->polish_evaluations;
    return 0;
}
