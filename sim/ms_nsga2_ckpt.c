/* ms_nsga2_ckpt.c - NSGA-II checkpoint writer and reader (format in ms_nsga2_ckpt.h). */
#include "ms_nsga2_ckpt.h"

#include "ms_atomic_file.h"
#include "ms_textfile.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAGIC "multisteer-nsga2-checkpoint"
#define MAXW (MS_GA_MAX_GENES + MS_NSGA2_MAX_OBJ + 8)
#define LINE_MAX_CHARS 8192

static int kv_ok(const ms_ckpt_kv *kv)
{
    if (!kv->key[0] || !kv->value[0])
        return 0;
    for (const char *c = kv->key; *c; c++)
        if (*c == ' ' || *c == '\t' || *c == '\n' || *c == '\r')
            return 0;
    for (const char *c = kv->value; *c; c++)
        if (*c == '\n' || *c == '\r')
            return 0;
    return kv->value[0] != ' ' && kv->value[strlen(kv->value) - 1] != ' ';
}

int ms_nsga2_ckpt_write(const char *path, const ms_nsga2 *a, const char *problem, const ms_ckpt_kv *extra,
                        uint32_t n_extra)
{
    int ok = a->started && problem && problem[0] && !strchr(problem, ' ') &&
             strlen(problem) < sizeof ((ms_ckpt_header *)0)->problem && n_extra <= MS_CKPT_MAX_EXTRA;
    for (uint32_t i = 0; ok && i < n_extra; i++)
        ok = kv_ok(&extra[i]);
    ms_atomic_file af;
    FILE *f = ms_atomic_begin(&af, path, ok);
    if (!f)
        return -1;
    ms_ckpt_writer w = { f, MS_CKPT_FNV_START, 0 };
    const ms_ga_settings *s = &a->set;
    const uint32_t P = s->pop, n = a->base.n_genes, m = a->prob.n_obj;
    ms_ckpt_put(&w, "%s %d\n", MAGIC, MS_NSGA2_CKPT_VERSION);
    ms_ckpt_put(&w, "problem %s\nn_genes %" PRIu32 "\nn_obj %" PRIu32 "\n", problem, n, m);
    for (uint32_t i = 0; i < n_extra; i++)
        ms_ckpt_put(&w, "extra %s %s\n", extra[i].key, extra[i].value);
    ms_ckpt_put(&w, "pop %" PRIu32 "\nmax_gen %" PRIu32 "\nmating %s\nmutation %s\nmutation_rate %" PRIu32 "\n", P,
                s->max_gen, ms_ga_mating_name(s->mating), ms_ga_mutation_name(s->mutation), s->mutation_rate);
    ms_ckpt_put(&w, "sbx_eta %a\npm_eta %a\nseed %" PRIu64 "\n", s->sbx_eta, s->pm_eta, s->seed);
    ms_ckpt_put(&w, "generation %" PRIu32 "\nevaluations %" PRIu64 "\n", a->generation, a->evaluations);
    ms_ckpt_put(&w, "rng %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %d %a\n", a->rng.s[0], a->rng.s[1],
                a->rng.s[2], a->rng.s[3], a->rng.have_spare ? 1 : 0, a->rng.spare);
    for (uint32_t g = 0; g <= a->generation; g++)
        ms_ckpt_put(&w, "hist %" PRIu32 " %" PRIu32 " %a %" PRIu64 "\n", g, a->hist[g].front_size,
                    a->hist[g].hypervolume, a->hist[g].evaluations);
    char line[LINE_MAX_CHARS];
    for (uint32_t i = 0; i < P; i++) {
        size_t o = (size_t)snprintf(line, sizeof line, "ind %" PRIu32 " %a %" PRIu32 " %a", i, a->viol[i], a->rank[i],
                                    a->crowd[i]);
        for (uint32_t k = 0; k < m && o < sizeof line; k++)
            o += (size_t)snprintf(line + o, sizeof line - o, " %a", ms_nsga2_obj(a, i)[k]);
        for (uint32_t k = 0; k < n && o < sizeof line; k++)
            o += (size_t)snprintf(line + o, sizeof line - o, " %a", ms_nsga2_genes(a, i)[k]);
        ms_ckpt_put(&w, "%s\n", line);
    }
    return ms_ckpt_commit(&w, &af);
}

/* ---- reading ------------------------------------------------------------------------------ */

static int parse_u64(const char *s, uint64_t *v)
{
    if (!s || !*s || *s == '-' || *s == '+')
        return -1;
    char *end;
    errno = 0;
    const unsigned long long x = strtoull(s, &end, 10);
    if (errno || *end)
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

/* A double as written: a hex float (%a), or "inf" (crowding distance, an infeasible objective). */
static int parse_d(const char *s, double *v)
{
    return s ? ms_ckpt_hex(s, 0, 1, v) : -1;
}

static int split(char *line, char **w, int max)
{
    int n = 0;
    char *save = NULL;
    for (char *t = strtok_r(line, " \t\r", &save); t; t = strtok_r(NULL, " \t\r", &save)) {
        if (n >= max)
            return max + 1; /* too many words: the caller's count check refuses the record */
        w[n++] = t;
    }
    return n;
}

/* The framing and checksum of text checked before anything in it is read (ms_ckpt_verify), then
 * its body (between the version line and the "end" line) copied: the copy (caller frees), *pos at
 * its start; or NULL with err. */
static char *body_of(const char *text, const char *name, const char **pos, char *err, size_t err_len)
{
    const char *end;
    if (ms_ckpt_verify(text, name, MAGIC, "multisteer NSGA-II checkpoint", MS_NSGA2_CKPT_VERSION,
                       "; version 1 has no checksum: rerun the study", &end, err, err_len))
        return NULL;
    const char *start = strchr(text, '\n') + 1;   /* ms_ckpt_verify found the first line */
    const size_t n = (size_t)(end - start);
    char *body = malloc(n + 1u);
    if (!body) {
        ms_text_errf(err, err_len, "%s: out of memory", name);
        return NULL;
    }
    memcpy(body, start, n);
    body[n] = '\0';
    *pos = body;
    return body;
}

/* The next non-empty line split into words: the count, 0 at the end, -1 when a line is too long. */
static int next_words(const char **pos, char *line, char **w, int *lineno)
{
    int r;
    while ((r = ms_text_next_line(pos, line, LINE_MAX_CHARS)) != 0) {
        (*lineno)++;
        if (r < 0)
            return -1;
        const int nw = split(line, w, MAXW);
        if (nw > 0)
            return nw;
    }
    return 0;
}

enum { H_PROBLEM = 1u, H_NGENES = 2u, H_NOBJ = 4u, H_POP = 8u, H_MAXGEN = 16u, H_MATING = 32u, H_MUTATION = 64u,
       H_RATE = 128u, H_SBX = 256u, H_PM = 512u, H_SEED = 1024u, H_GEN = 2048u, H_ALL = 4095u };

int ms_nsga2_ckpt_parse_header(const char *text, const char *path, ms_nsga2_ckpt_header *h, char *err,
                               size_t err_len)
{
    memset(h, 0, sizeof *h);
    ms_ga_settings_default(&h->ga.set);
    const char *pos;
    char *body = body_of(text, path, &pos, err, err_len);
    if (!body)
        return -1;
    char line[LINE_MAX_CHARS];
    char *w[MAXW + 1];
    int lineno = 1, rc = -1, nw;
    unsigned have = 0;
    while ((nw = next_words(&pos, line, w, &lineno)) != 0) {
        if (nw < 0) {
            ms_text_errf(err, err_len, "%s:%d: line too long", path, lineno);
            goto out;
        }
        const char *k = w[0];
        unsigned bit = 0;
        int bad = 0;
        ms_ga_settings *s = &h->ga.set;
        if (!strcmp(k, "problem") && nw == 2) {
            bit = H_PROBLEM;
            bad = strlen(w[1]) >= sizeof h->ga.problem;
            snprintf(h->ga.problem, sizeof h->ga.problem, "%s", w[1]);
        } else if (!strcmp(k, "n_genes") && nw == 2) {
            bit = H_NGENES;
            bad = parse_u32(w[1], &h->ga.n_genes) || h->ga.n_genes < 1 || h->ga.n_genes > MS_GA_MAX_GENES;
        } else if (!strcmp(k, "n_obj") && nw == 2) {
            bit = H_NOBJ;
            bad = parse_u32(w[1], &h->n_obj) || h->n_obj < 1 || h->n_obj > MS_NSGA2_MAX_OBJ;
        } else if (!strcmp(k, "extra") && nw >= 3) {
            if (h->ga.n_extra >= MS_CKPT_MAX_EXTRA || strlen(w[1]) >= sizeof h->ga.extra[0].key) {
                bad = 1;
            } else {
                ms_ckpt_kv *kv = &h->ga.extra[h->ga.n_extra++];
                snprintf(kv->key, sizeof kv->key, "%s", w[1]);
                for (uint32_t i = 0; i + 1u < h->ga.n_extra; i++)
                    bad |= !strcmp(h->ga.extra[i].key, kv->key); /* each key once */
                kv->value[0] = '\0';
                for (int i = 2; i < nw && !bad; i++) {
                    const size_t l = strlen(kv->value);
                    const int wr = snprintf(kv->value + l, sizeof kv->value - l, "%s%s", i > 2 ? " " : "", w[i]);
                    bad = wr < 0 || (size_t)wr >= sizeof kv->value - l;
                }
            }
        } else if (!strcmp(k, "pop") && nw == 2) {
            bit = H_POP;
            bad = parse_u32(w[1], &s->pop);
        } else if (!strcmp(k, "max_gen") && nw == 2) {
            bit = H_MAXGEN;
            bad = parse_u32(w[1], &s->max_gen);
        } else if (!strcmp(k, "mating") && nw == 2) {
            bit = H_MATING;
            bad = !ms_ga_mating_parse(w[1], &s->mating);
        } else if (!strcmp(k, "mutation") && nw == 2) {
            bit = H_MUTATION;
            bad = !ms_ga_mutation_parse(w[1], &s->mutation);
        } else if (!strcmp(k, "mutation_rate") && nw == 2) {
            bit = H_RATE;
            bad = parse_u32(w[1], &s->mutation_rate);
        } else if (!strcmp(k, "sbx_eta") && nw == 2) {
            bit = H_SBX;
            bad = parse_d(w[1], &s->sbx_eta);
        } else if (!strcmp(k, "pm_eta") && nw == 2) {
            bit = H_PM;
            bad = parse_d(w[1], &s->pm_eta);
        } else if (!strcmp(k, "seed") && nw == 2) {
            bit = H_SEED;
            bad = parse_u64(w[1], &s->seed);
        } else if (!strcmp(k, "generation") && nw == 2) {
            bit = H_GEN;
            bad = parse_u32(w[1], &h->ga.generation);
        } else if (!strcmp(k, "evaluations") || !strcmp(k, "rng") || !strcmp(k, "hist") || !strcmp(k, "ind")) {
            /* state records: ms_nsga2_ckpt_read_state checks them */
        } else {
            bad = 1;
        }
        if (bit && (have & bit))
            bad = 1; /* a record twice */
        have |= bit;
        if (bad) {
            ms_text_errf(err, err_len, "%s:%d: bad record '%s' (unknown, repeated, wrong value or field count)",
                         path, lineno, k);
            goto out;
        }
    }
    if (have != H_ALL) {
        ms_text_errf(err, err_len, "%s: a settings record is missing", path);
        goto out;
    }
    if (h->ga.set.pop < 4 || h->ga.set.pop > MS_GA_MAX_POP || h->ga.set.pop % 2u || h->ga.set.max_gen < 1 ||
        h->ga.set.max_gen > 1000000u || h->ga.generation > h->ga.set.max_gen || h->ga.set.mutation_rate > h->ga.n_genes ||
        !(h->ga.set.sbx_eta > 0.0) || !(h->ga.set.pm_eta > 0.0) || isinf(h->ga.set.sbx_eta) || isinf(h->ga.set.pm_eta)) {
        ms_text_errf(err, err_len, "%s: settings out of range (pop %u, max_gen %u, generation %u, mutation_rate %u)",
                     path, h->ga.set.pop, h->ga.set.max_gen, h->ga.generation, h->ga.set.mutation_rate);
        goto out;
    }
    rc = 0;
out:
    free(body);
    return rc;
}

int ms_nsga2_ckpt_parse_state(const char *text, const char *path, ms_nsga2 *a, char *err, size_t err_len)
{
    ms_nsga2_ckpt_header h;
    if (ms_nsga2_ckpt_parse_header(text, path, &h, err, err_len))
        return -1;
    const ms_ga_settings *s = &a->set;
    const uint32_t P = s->pop, n = a->base.n_genes, m = a->prob.n_obj;
    if (h.ga.n_genes != n || h.n_obj != m || h.ga.set.pop != P || h.ga.set.max_gen != s->max_gen ||
        h.ga.set.mating != s->mating || h.ga.set.mutation != s->mutation || h.ga.set.mutation_rate != s->mutation_rate ||
        h.ga.set.seed != s->seed || h.ga.set.sbx_eta != s->sbx_eta || h.ga.set.pm_eta != s->pm_eta) {
        ms_text_errf(err, err_len, "%s: the checkpoint's settings are not this run's", path);
        return -1;
    }
    const char *pos;
    char *body = body_of(text, path, &pos, err, err_len);
    if (!body)
        return -1;
    char line[LINE_MAX_CHARS];
    char *w[MAXW + 1];
    int lineno = 1, rc = -1, nw;
    uint32_t n_ind = 0, n_hist = 0;
    unsigned have = 0;
    a->generation = h.ga.generation;
    while ((nw = next_words(&pos, line, w, &lineno)) > 0) {
        const char *k = w[0];
        int bad = 0;
        if (!strcmp(k, "evaluations")) {
            bad = nw != 2 || (have & 1u) || parse_u64(w[1], &a->evaluations) ||
                  a->evaluations != (uint64_t)P * ((uint64_t)h.ga.generation + 1u);
            have |= 1u;
        } else if (!strcmp(k, "rng")) {
            uint32_t sp = 0;
            bad = nw != 7 || (have & 2u);
            for (int i = 0; i < 4 && !bad; i++)
                bad = parse_u64(w[1 + i], &a->rng.s[i]);
            bad = bad || parse_u32(w[5], &sp) || sp > 1 || parse_d(w[6], &a->rng.spare) || isinf(a->rng.spare) ||
                  (a->rng.s[0] | a->rng.s[1] | a->rng.s[2] | a->rng.s[3]) == 0;
            a->rng.have_spare = sp != 0;
            have |= 2u;
        } else if (!strcmp(k, "hist")) {
            uint32_t g = 0;
            bad = nw != 5 || parse_u32(w[1], &g) || g != n_hist || g > h.ga.generation;
            if (!bad) {
                ms_nsga2_gen_stats *st = &a->hist[g];
                bad = parse_u32(w[2], &st->front_size) || st->front_size > P || parse_d(w[3], &st->hypervolume) ||
                      !(st->hypervolume >= 0.0) || isinf(st->hypervolume) || parse_u64(w[4], &st->evaluations) ||
                      st->evaluations != (uint64_t)P * ((uint64_t)g + 1u);
                n_hist++;
            }
        } else if (!strcmp(k, "ind")) {
            uint32_t slot = 0;
            bad = nw != (int)(n + m + 5u) || parse_u32(w[1], &slot) || slot != n_ind || slot >= P;
            if (!bad) {
                bad = parse_d(w[2], &a->viol[slot]) || !(a->viol[slot] >= 0.0) || parse_u32(w[3], &a->rank[slot]) ||
                      a->rank[slot] >= 2u * P || parse_d(w[4], &a->crowd[slot]) || !(a->crowd[slot] >= 0.0);
                double *o = a->obj + (size_t)slot * m, *x = a->genes + (size_t)slot * n;
                for (uint32_t j = 0; j < m && !bad; j++)
                    bad = parse_d(w[5 + j], &o[j]);
                for (uint32_t j = 0; j < n && !bad; j++)
                    bad = parse_d(w[5 + m + j], &x[j]) || ms_ga_snap(&a->base, j, x[j]) != x[j];
                /* survival order: rank ascending, then crowding distance descending */
                if (!bad && slot > 0)
                    bad = a->rank[slot] < a->rank[slot - 1] ||
                          (a->rank[slot] == a->rank[slot - 1] && a->crowd[slot] > a->crowd[slot - 1]);
                n_ind++;
            }
        }
        if (bad) {
            ms_text_errf(err, err_len, "%s:%d: bad record '%s' (wrong value, order or field count)", path, lineno, k);
            goto out;
        }
    }
    if (nw < 0) {
        ms_text_errf(err, err_len, "%s:%d: line too long", path, lineno);
        goto out;
    }
    if (have != 3u || n_ind != P || n_hist != h.ga.generation + 1u) {
        ms_text_errf(err, err_len, "%s: incomplete state (%u of %u individuals, %u of %u generations)", path, n_ind, P,
                     n_hist, h.ga.generation + 1u);
        goto out;
    }
    {
        /* the last statistics line is what the population gives */
        uint32_t *idx = a->front;
        if (ms_nsga2_front(a, idx) != a->hist[h.ga.generation].front_size) {
            ms_text_errf(err, err_len, "%s: the last 'hist' record does not match the population", path);
            goto out;
        }
    }
    a->started = true;
    rc = 0;
out:
    free(body);
    return rc;
}

int ms_nsga2_ckpt_read_header(const char *path, ms_nsga2_ckpt_header *h, char *err, size_t err_len)
{
    char vis[512];
    char *text = ms_ckpt_read_text(path, vis, sizeof vis, err, err_len);
    if (!text) {
        memset(h, 0, sizeof *h);
        return -1;
    }
    const int rc = ms_nsga2_ckpt_parse_header(text, vis, h, err, err_len);
    free(text);
    return rc;
}

int ms_nsga2_ckpt_read_state(const char *path, ms_nsga2 *a, char *err, size_t err_len)
{
    char vis[512];
    char *text = ms_ckpt_read_text(path, vis, sizeof vis, err, err_len);
    if (!text)
        return -1;
    const int rc = ms_nsga2_ckpt_parse_state(text, vis, a, err, err_len);
    free(text);
    return rc;
}
