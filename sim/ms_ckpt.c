/* ms_ckpt.c - GA checkpoint writer and reader (format in ms_ckpt.h). */
#include "ms_ckpt.h"

#include "ms_atomic_file.h"
#include "ms_textfile.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAGIC "multisteer-ga-checkpoint"

int ms_ckpt_write(const char *path, const ms_ga *ga, const char *problem,
                  const ms_ckpt_kv *extra, uint32_t n_extra)
{
    ms_atomic_file af;
    FILE *f = ms_atomic_begin(&af, path, n_extra <= MS_CKPT_MAX_EXTRA);
    if (!f)
        return -1;
    const ms_ga_settings *s = &ga->set;
    const uint32_t P = s->pop, n = ga->prob.n_genes;
    fprintf(f, "%s %d\n", MAGIC, MS_CKPT_VERSION);
    fprintf(f, "problem %s\nn_genes %" PRIu32 "\n", problem, n);
    for (uint32_t i = 0; i < n_extra; i++)
        fprintf(f, "extra %s %s\n", extra[i].key, extra[i].value);
    fprintf(f, "pop %" PRIu32 "\nn_elite %" PRIu32 "\n", P, s->n_elite);
    fprintf(f, "selection %s\npairing %s\nmating %s\nmutation %s\n",
            ms_ga_selection_name(s->selection), ms_ga_pairing_name(s->pairing),
            ms_ga_mating_name(s->mating), ms_ga_mutation_name(s->mutation));
    fprintf(f, "mutation_rate %" PRIu32 "\ntournament_size %" PRIu32 "\n", s->mutation_rate,
            s->tournament_size);
    fprintf(f, "sbx_eta %a\npm_eta %a\n", s->sbx_eta, s->pm_eta);
    fprintf(f, "max_gen %" PRIu32 "\nstall_gen %" PRIu32 "\n", s->max_gen, s->stall_gen);
    fprintf(f, "avg_target %d %a\nbest_target %d %a\n", s->use_avg_target ? 1 : 0, s->avg_target,
            s->use_best_target ? 1 : 0, s->best_target);
    fprintf(f, "seed %" PRIu64 "\n", s->seed);
    fprintf(f, "generation %" PRIu32 "\nevaluations %" PRIu64 "\nlast_improvement %" PRIu32 "\n",
            ga->generation, ga->evaluations, ga->last_improvement);
    fprintf(f, "best_ever %a %a\n", ga->best_ever.fitness, ga->best_ever.violation);
    fprintf(f, "rng %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %d %a\n", ga->rng.s[0],
            ga->rng.s[1], ga->rng.s[2], ga->rng.s[3], ga->rng.have_spare ? 1 : 0, ga->rng.spare);
    for (uint32_t g = 0; g <= ga->generation; g++) {
        const ms_ga_gen_stats *h = &ga->hist[g];
        fprintf(f, "hist %" PRIu32 " %a %a %a %" PRIu64 "\n", g, h->best, h->best_violation,
                h->average, h->evaluations);
    }
    for (uint32_t i = 0; i < P; i++) {
        fprintf(f, "ind %" PRIu32 " %a %a", i, ga->res[i].fitness, ga->res[i].violation);
        const double *x = ms_ga_genes(ga, i);
        for (uint32_t k = 0; k < n; k++)
            fprintf(f, " %a", x[k]);
        fputc('\n', f);
    }
    fprintf(f, "end\n");
    return ms_atomic_commit(&af);
}


/* Parse "%u"-style unsigned values with full checking. */
static int parse_u64(const char *s, uint64_t *v)
{
    if (!s || !*s)
        return -1;
    char *end;
    errno = 0;
    const unsigned long long x = strtoull(s, &end, 10);
    if (errno || *end || s[0] == '-')
        return -1;
    *v = (uint64_t)x;
    return 0;
}

static int parse_u32(const char *s, uint32_t *v)
{
    uint64_t x;
    if (parse_u64(s, &x) || x > UINT32_MAX)
        return -1;
    *v = (uint32_t)x;
    return 0;
}

static int parse_d(const char *s, double *v)
{
    if (!s || !*s)
        return -1;
    char *end;
    *v = strtod(s, &end);
    return *end ? -1 : 0;
}

/* Split line into at most max words (in place); returns the count. */
static int split(char *line, char **w, int max)
{
    int n = 0;
    char *save = NULL;
    for (char *t = strtok_r(line, " \t\r\n", &save); t && n < max; t = strtok_r(NULL, " \t\r\n", &save))
        w[n++] = t;
    return n;
}

#define MAXW (MS_GA_MAX_GENES + 8)

/* The next non-empty line of f split into words (w[MAXW]): the word count, or 0 at the end. */
static int next_words(FILE *f, char *line, size_t cap, char **w, int *lineno)
{
    while (fgets(line, (int)cap, f)) {
        (*lineno)++;
        const int nw = split(line, w, MAXW);
        if (nw > 0)
            return nw;
    }
    return 0;
}

/* The checkpoint file for reading, or NULL with "path: why" in err. */
static FILE *open_read(const char *path, char *err, size_t err_len)
{
    FILE *f = fopen(path, "r");
    if (!f)
        ms_text_errf(err, err_len, "%s: %s", path, strerror(errno));
    return f;
}

int ms_ckpt_read_header(const char *path, ms_ckpt_header *h, char *err, size_t err_len)
{
    memset(h, 0, sizeof *h);
    ms_ga_settings_default(&h->set);
    FILE *f = open_read(path, err, err_len);
    if (!f)
        return -1;
    char line[8192];
    char *w[MAXW];
    int lineno = 0, rc = -1, have_end = 0;
    if (!fgets(line, sizeof line, f) || split(line, w, MAXW) != 2 || strcmp(w[0], MAGIC)) {
        ms_text_errf(err, err_len, "%s:1: not a multisteer GA checkpoint", path);
        goto out;
    }
    if (strcmp(w[1], "1")) {
        ms_text_errf(err, err_len, "%s:1: checkpoint version %s (this program reads version %d)", path, w[1],
             MS_CKPT_VERSION);
        goto out;
    }
    lineno = 1;
    int nw;
    while ((nw = next_words(f, line, sizeof line, w, &lineno)) > 0) {
        const char *k = w[0];
        int bad = 0;
        ms_ga_settings *s = &h->set;
        if (!strcmp(k, "end")) {
            have_end = 1;
            break;
        } else if (!strcmp(k, "problem") && nw == 2) {
            snprintf(h->problem, sizeof h->problem, "%s", w[1]);
        } else if (!strcmp(k, "n_genes") && nw == 2) {
            bad = parse_u32(w[1], &h->n_genes);
        } else if (!strcmp(k, "extra") && nw >= 2) {
            if (h->n_extra >= MS_CKPT_MAX_EXTRA) {
                bad = 1;
            } else {
                ms_ckpt_kv *kv = &h->extra[h->n_extra++];
                snprintf(kv->key, sizeof kv->key, "%s", w[1]);
                kv->value[0] = '\0';
                for (int i = 2; i < nw; i++) {
                    size_t l = strlen(kv->value);
                    snprintf(kv->value + l, sizeof kv->value - l, "%s%s", i > 2 ? " " : "", w[i]);
                }
            }
        } else if (!strcmp(k, "pop") && nw == 2) {
            bad = parse_u32(w[1], &s->pop);
        } else if (!strcmp(k, "n_elite") && nw == 2) {
            bad = parse_u32(w[1], &s->n_elite);
        } else if (!strcmp(k, "selection") && nw == 2) {
            bad = !ms_ga_selection_parse(w[1], &s->selection);
        } else if (!strcmp(k, "pairing") && nw == 2) {
            bad = !ms_ga_pairing_parse(w[1], &s->pairing);
        } else if (!strcmp(k, "mating") && nw == 2) {
            bad = !ms_ga_mating_parse(w[1], &s->mating);
        } else if (!strcmp(k, "mutation") && nw == 2) {
            bad = !ms_ga_mutation_parse(w[1], &s->mutation);
        } else if (!strcmp(k, "mutation_rate") && nw == 2) {
            bad = parse_u32(w[1], &s->mutation_rate);
        } else if (!strcmp(k, "tournament_size") && nw == 2) {
            bad = parse_u32(w[1], &s->tournament_size);
        } else if (!strcmp(k, "sbx_eta") && nw == 2) {
            bad = parse_d(w[1], &s->sbx_eta);
        } else if (!strcmp(k, "pm_eta") && nw == 2) {
            bad = parse_d(w[1], &s->pm_eta);
        } else if (!strcmp(k, "max_gen") && nw == 2) {
            bad = parse_u32(w[1], &s->max_gen);
        } else if (!strcmp(k, "stall_gen") && nw == 2) {
            bad = parse_u32(w[1], &s->stall_gen);
        } else if ((!strcmp(k, "avg_target") || !strcmp(k, "best_target")) && nw == 3) {
            uint32_t use = 0;
            double v = 0.0;
            bad = parse_u32(w[1], &use) || use > 1 || parse_d(w[2], &v);
            if (!bad && k[0] == 'a') {
                s->use_avg_target = use != 0;
                s->avg_target = v;
            } else if (!bad) {
                s->use_best_target = use != 0;
                s->best_target = v;
            }
        } else if (!strcmp(k, "seed") && nw == 2) {
            bad = parse_u64(w[1], &s->seed);
        } else if (!strcmp(k, "generation") && nw == 2) {
            bad = parse_u32(w[1], &h->generation);
        } else if (!strcmp(k, "evaluations") || !strcmp(k, "last_improvement") ||
                   !strcmp(k, "best_ever") || !strcmp(k, "rng") || !strcmp(k, "hist") ||
                   !strcmp(k, "ind")) {
            /* state records: read by ms_ckpt_read_state */
        } else {
            bad = 1;
        }
        if (bad) {
            ms_text_errf(err, err_len, "%s:%d: bad record '%s' (wrong value or field count)", path, lineno, k);
            goto out;
        }
    }
    if (!have_end) {
        ms_text_errf(err, err_len, "%s: truncated (no 'end' record)", path);
        goto out;
    }
    if (h->n_genes < 1 || h->n_genes > MS_GA_MAX_GENES || h->set.pop < 4 ||
        h->set.pop > MS_GA_MAX_POP || h->generation > h->set.max_gen) {
        ms_text_errf(err, err_len, "%s: inconsistent header (n_genes %u, pop %u, generation %u, max_gen %u)",
             path, h->n_genes, h->set.pop, h->generation, h->set.max_gen);
        goto out;
    }
    rc = 0;
out:
    fclose(f);
    return rc;
}

int ms_ckpt_read_state(const char *path, ms_ga *ga, char *err, size_t err_len)
{
    ms_ckpt_header h;
    if (ms_ckpt_read_header(path, &h, err, err_len))
        return -1;
    const uint32_t P = ga->set.pop, n = ga->prob.n_genes;
    if (h.n_genes != n || h.set.pop != P || h.set.max_gen != ga->set.max_gen) {
        ms_text_errf(err, err_len, "%s: checkpoint does not match the run (n_genes/pop/max_gen)", path);
        return -1;
    }
    FILE *f = open_read(path, err, err_len);
    if (!f)
        return -1;
    char line[8192];
    char *w[MAXW];
    int lineno = 0, rc = -1;
    uint32_t n_ind = 0, n_hist = 0, have = 0;
    ga->generation = h.generation;
    int nw;
    while ((nw = next_words(f, line, sizeof line, w, &lineno)) > 0) {
        const char *k = w[0];
        int bad = 0;
        if (!strcmp(k, "evaluations") && nw == 2) {
            bad = parse_u64(w[1], &ga->evaluations);
            have |= 1u;
        } else if (!strcmp(k, "last_improvement") && nw == 2) {
            bad = parse_u32(w[1], &ga->last_improvement) || ga->last_improvement > h.generation;
            have |= 2u;
        } else if (!strcmp(k, "best_ever") && nw == 3) {
            bad = parse_d(w[1], &ga->best_ever.fitness) || parse_d(w[2], &ga->best_ever.violation);
            have |= 4u;
        } else if (!strcmp(k, "rng") && nw == 7) {
            uint32_t sp = 0;
            for (int i = 0; i < 4; i++)
                bad |= parse_u64(w[1 + i], &ga->rng.s[i]);
            bad |= parse_u32(w[5], &sp) || sp > 1 || parse_d(w[6], &ga->rng.spare);
            ga->rng.have_spare = sp != 0;
            if ((ga->rng.s[0] | ga->rng.s[1] | ga->rng.s[2] | ga->rng.s[3]) == 0)
                bad = 1;
            have |= 8u;
        } else if (!strcmp(k, "hist") && nw == 6) {
            uint32_t g = 0;
            bad = parse_u32(w[1], &g) || g != n_hist || g > h.generation;
            if (!bad) {
                ms_ga_gen_stats *st = &ga->hist[g];
                bad = parse_d(w[2], &st->best) || parse_d(w[3], &st->best_violation) ||
                      parse_d(w[4], &st->average) || parse_u64(w[5], &st->evaluations);
                n_hist++;
            }
        } else if (!strcmp(k, "ind") && nw == (int)n + 4) {
            uint32_t slot = 0;
            bad = parse_u32(w[1], &slot) || slot != n_ind || slot >= P;
            if (!bad) {
                bad = parse_d(w[2], &ga->res[slot].fitness) || parse_d(w[3], &ga->res[slot].violation);
                double *x = ga->genes + (size_t)slot * n;
                for (uint32_t j = 0; j < n && !bad; j++)
                    bad = parse_d(w[4 + j], &x[j]);
                n_ind++;
            }
        } else if (!strcmp(k, "ind") || !strcmp(k, "hist")) {
            bad = 1;
        } else if (!strcmp(k, "end")) {
            break;
        }
        if (bad) {
            ms_text_errf(err, err_len, "%s:%d: bad record '%s'", path, lineno, k);
            goto out;
        }
    }
    if (have != 15u || n_ind != P || n_hist != h.generation + 1u) {
        ms_text_errf(err, err_len, "%s: incomplete state (%u of %u individuals, %u of %u generations)", path,
             n_ind, P, n_hist, h.generation + 1u);
        goto out;
    }
    ga->started = true;
    ga->term = ms_ga_check_termination(ga);
    rc = 0;
out:
    fclose(f);
    return rc;
}

const char *ms_ckpt_extra(const ms_ckpt_header *h, const char *key)
{
    for (uint32_t i = 0; i < h->n_extra; i++)
        if (!strcmp(h->extra[i].key, key))
            return h->extra[i].value;
    return NULL;
}
