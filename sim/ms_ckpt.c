/* ms_ckpt.c - GA checkpoint writer and reader (format and checks in ms_ckpt.h). */
#include "ms_ckpt.h"

#include "ms_atomic_file.h"
#include "ms_textfile.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAGIC "multisteer-ga-checkpoint"
#define LINE_MAX_CHARS 8192u
#define FITNESS_MAX 1e15   /* |fitness| of any problem here, failures (-1e12) included */

uint64_t ms_ckpt_fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *s = data;
    for (size_t i = 0; i < n; i++) {
        h ^= s[i];
        h *= 1099511628211ull;
    }
    return h;
}

/* ---- writer --------------------------------------------------------------- */

void ms_ckpt_put(ms_ckpt_writer *w, const char *fmt, ...)
{
    char line[LINE_MAX_CHARS];
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof line) {
        w->bad = 1;   /* never reached with MS_GA_MAX_GENES genes; a cut record would be refused */
        return;
    }
    w->hash = ms_ckpt_fnv1a(w->hash, line, (size_t)n);
    if (fputs(line, w->f) == EOF)
        w->bad = 1;
}

int ms_ckpt_commit(ms_ckpt_writer *w, ms_atomic_file *af)
{
    if (fprintf(w->f, "end %016" PRIx64 "\n", w->hash) < 0)
        w->bad = 1;
    if (w->bad) {
        ms_atomic_abort(af);
        errno = EIO;
        return -1;
    }
    return ms_atomic_commit(af);
}

/* A word of the format: non-empty, at most cap - 1 bytes, no blank or line end. */
static int word_ok(const char *s, size_t cap, int blanks_inside)
{
    const size_t n = strlen(s);
    if (n == 0 || n >= cap || s[0] == ' ' || s[n - 1] == ' ')
        return 0;
    for (size_t i = 0; i < n; i++)
        if ((unsigned char)s[i] < 0x20 || s[i] == 0x7f || (!blanks_inside && s[i] == ' '))
            return 0;
    return 1;
}

int ms_ckpt_write(const char *path, const ms_ga *ga, const char *problem,
                  const ms_ckpt_kv *extra, uint32_t n_extra)
{
    if (n_extra > MS_CKPT_MAX_EXTRA || !word_ok(problem, sizeof ((ms_ckpt_header *)0)->problem, 0)) {
        errno = EINVAL;
        return -1;
    }
    for (uint32_t i = 0; i < n_extra; i++)
        if (!word_ok(extra[i].key, sizeof extra[i].key, 0) || !word_ok(extra[i].value, sizeof extra[i].value, 1)) {
            errno = EINVAL;
            return -1;
        }
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) != 0)
        return -1;
    ms_ckpt_writer w = {af.f, MS_CKPT_FNV_START, 0};
    const ms_ga_settings *s = &ga->set;
    const uint32_t P = s->pop, n = ga->prob.n_genes;
    ms_ckpt_put(&w, "%s %d\n", MAGIC, MS_CKPT_VERSION);
    ms_ckpt_put(&w, "problem %s\nn_genes %" PRIu32 "\n", problem, n);
    for (uint32_t i = 0; i < n_extra; i++)
        ms_ckpt_put(&w, "extra %s %s\n", extra[i].key, extra[i].value);
    ms_ckpt_put(&w, "pop %" PRIu32 "\nn_elite %" PRIu32 "\n", P, s->n_elite);
    ms_ckpt_put(&w, "selection %s\npairing %s\nmating %s\nmutation %s\n", ms_ga_selection_name(s->selection),
        ms_ga_pairing_name(s->pairing), ms_ga_mating_name(s->mating), ms_ga_mutation_name(s->mutation));
    ms_ckpt_put(&w, "mutation_rate %" PRIu32 "\ntournament_size %" PRIu32 "\n", s->mutation_rate, s->tournament_size);
    ms_ckpt_put(&w, "sbx_eta %a\npm_eta %a\n", s->sbx_eta, s->pm_eta);
    ms_ckpt_put(&w, "max_gen %" PRIu32 "\nstall_gen %" PRIu32 "\n", s->max_gen, s->stall_gen);
    ms_ckpt_put(&w, "avg_target %d %a\nbest_target %d %a\n", s->use_avg_target ? 1 : 0, s->avg_target,
        s->use_best_target ? 1 : 0, s->best_target);
    ms_ckpt_put(&w, "seed %" PRIu64 "\n", s->seed);
    ms_ckpt_put(&w, "generation %" PRIu32 "\nevaluations %" PRIu64 "\nlast_improvement %" PRIu32 "\n", ga->generation,
        ga->evaluations, ga->last_improvement);
    ms_ckpt_put(&w, "best_ever %a %a\n", ga->best_ever.fitness, ga->best_ever.violation);
    ms_ckpt_put(&w, "rng %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %d %a\n", ga->rng.s[0], ga->rng.s[1],
        ga->rng.s[2], ga->rng.s[3], ga->rng.have_spare ? 1 : 0, ga->rng.spare);
    for (uint32_t g = 0; g <= ga->generation; g++) {
        const ms_ga_gen_stats *h = &ga->hist[g];
        ms_ckpt_put(&w, "hist %" PRIu32 " %a %a %a %" PRIu64 "\n", g, h->best, h->best_violation, h->average,
            h->evaluations);
    }
    char line[LINE_MAX_CHARS];
    for (uint32_t i = 0; i < P; i++) {
        size_t o = (size_t)snprintf(line, sizeof line, "ind %" PRIu32 " %a %a", i, ga->res[i].fitness,
                                    ga->res[i].violation);
        const double *x = ms_ga_genes(ga, i);
        for (uint32_t k = 0; k < n && o < sizeof line; k++)
            o += (size_t)snprintf(line + o, sizeof line - o, " %a", x[k]);
        ms_ckpt_put(&w, "%s\n", line);
    }
    return ms_ckpt_commit(&w, &af);
}

/* ---- reader --------------------------------------------------------------- */

static int parse_u64(const char *s, uint64_t *v) { return ms_text_uint(s, 0, UINT64_MAX, v); }

static int parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *v)
{
    uint64_t x;
    if (ms_text_uint(s, lo, hi, &x))
        return -1;
    *v = (uint32_t)x;
    return 0;
}

/* A C99 hex float as %a writes it ([-]0xH[.H*]p[+-]D), or "-inf" when
 * neg_inf, "inf" when pos_inf; never NaN. */
int ms_ckpt_hex(const char *s, int neg_inf, int pos_inf, double *v)
{
    if (neg_inf && !strcmp(s, "-inf")) {
        *v = -INFINITY;
        return 0;
    }
    if (pos_inf && !strcmp(s, "inf")) {
        *v = INFINITY;
        return 0;
    }
    const char *p = s;
    if (*p == '-')
        p++;
    if (p[0] != '0' || p[1] != 'x')
        return -1;
    p += 2;
    size_t digits = 0;
    while ((*p >= '0' && *p <= '9') || (*p >= 'a' && *p <= 'f')) {
        p++;
        digits++;
    }
    if (*p == '.') {
        p++;
        while ((*p >= '0' && *p <= '9') || (*p >= 'a' && *p <= 'f')) {
            p++;
            digits++;
        }
    }
    if (digits == 0 || *p++ != 'p')
        return -1;
    if (*p == '+' || *p == '-')
        p++;
    if (!(*p >= '0' && *p <= '9'))
        return -1;
    while (*p >= '0' && *p <= '9')
        p++;
    if (*p)
        return -1;
    char *end;
    errno = 0;
    const double d = strtod(s, &end);
    if (*end || !isfinite(d))
        return -1;
    *v = d;
    return 0;
}

/* A fitness: finite with |f| <= FITNESS_MAX, or -inf (a NaN result ranks so). */
static int parse_fitness(const char *s, double *v)
{
    return ms_ckpt_hex(s, 1, 0, v) || (isfinite(*v) && fabs(*v) > FITNESS_MAX) ? -1 : 0;
}

/* A violation: >= 0, +inf allowed (a NaN violation ranks so). */
static int parse_violation(const char *s, double *v)
{
    return ms_ckpt_hex(s, 0, 1, v) || !(*v >= 0.0) ? -1 : 0;
}

/* Split line into at most max words (in place); the count, -1 when there are more. */
static int split(char *line, char **w, int max)
{
    int n = 0;
    char *save = NULL;
    for (char *t = strtok_r(line, " \t\r", &save); t; t = strtok_r(NULL, " \t\r", &save)) {
        if (n == max)
            return -1;
        w[n++] = t;
    }
    return n;
}

#define MAXW ((int)MS_GA_MAX_GENES + 8)

/* The records of the format, each at most once except extra, hist, ind. */
enum {
    R_PROBLEM, R_N_GENES, R_POP, R_N_ELITE, R_SELECTION, R_PAIRING, R_MATING, R_MUTATION, R_MUTATION_RATE,
    R_TOURNAMENT, R_SBX_ETA, R_PM_ETA, R_MAX_GEN, R_STALL_GEN, R_AVG_TARGET, R_BEST_TARGET, R_SEED,
    R_GENERATION, R_EVALUATIONS, R_LAST_IMPROVEMENT, R_BEST_EVER, R_RNG, R_COUNT
};
static const char *const record_name[R_COUNT] = {
    "problem", "n_genes", "pop", "n_elite", "selection", "pairing", "mating", "mutation", "mutation_rate",
    "tournament_size", "sbx_eta", "pm_eta", "max_gen", "stall_gen", "avg_target", "best_target", "seed",
    "generation", "evaluations", "last_improvement", "best_ever", "rng",
};

static int record_of(const char *k)
{
    for (int i = 0; i < R_COUNT; i++)
        if (!strcmp(record_name[i], k))
            return i;
    return -1;
}

int ms_ckpt_verify(const char *text, const char *name, const char *magic, const char *what, int version,
                   const char *old_hint, const char **body_end, char *err, size_t err_len)
{
    const char *nl = strchr(text, '\n');
    const size_t l1 = nl ? (size_t)(nl - text) : strlen(text);
    const size_t lm = strlen(magic);
    if (l1 <= lm + 1 || strncmp(text, magic, lm) || text[lm] != ' ') {
        ms_text_errf(err, err_len, "%s:1: not a %s", name, what);
        return -1;
    }
    char ver[16], vis[64], want[16];
    size_t lv = l1 - lm - 1;
    if (lv > 0 && text[lm + lv] == '\r')
        lv--;   /* a CR LF line end */
    if (lv >= sizeof ver || lv == 0) {
        ms_text_errf(err, err_len, "%s:1: not a %s (bad version field)", name, what);
        return -1;
    }
    memcpy(ver, text + lm + 1, lv);
    ver[lv] = '\0';
    snprintf(want, sizeof want, "%d", version);
    if (strcmp(ver, want)) {
        ms_text_errf(err, err_len, "%s:1: %s version %s (this program reads version %d%s)", name, what,
             ms_text_visible(ver, vis, sizeof vis), version,
             old_hint && version > 1 && !strcmp(ver, "1") ? old_hint : "");
        return -1;
    }
    const size_t n = strlen(text);
    if (n == 0 || text[n - 1] != '\n') {
        ms_text_errf(err, err_len, "%s: truncated (the last line has no line end)", name);
        return -1;
    }
    const char *last = text + n - 1;
    while (last > text && last[-1] != '\n')
        last--;
    uint64_t stored = 0;
    int ok = !strncmp(last, "end ", 4) && (size_t)(text + n - 1 - (last + 4)) == 16u;
    for (const char *p = last + 4; ok && p < text + n - 1; p++) {
        const int d = (*p >= '0' && *p <= '9') ? *p - '0' : (*p >= 'a' && *p <= 'f') ? *p - 'a' + 10 : -1;
        if (d < 0)
            ok = 0;
        else
            stored = (stored << 4) | (uint64_t)d;
    }
    if (!ok) {
        ms_text_errf(err, err_len, "%s: truncated or damaged (the last line is not 'end <16 hex digits>')", name);
        return -1;
    }
    const uint64_t h = ms_ckpt_fnv1a(MS_CKPT_FNV_START, text, (size_t)(last - text));
    if (h != stored) {
        ms_text_errf(err, err_len,
             "%s: checksum mismatch (stored %016" PRIx64 ", computed %016" PRIx64 "): the file was damaged or "
             "edited; not used",
             name, stored, h);
        return -1;
    }
    *body_end = last;
    return 0;
}

/* Version line and checksum of a GA checkpoint; *body_end: the start of the "end" line. */
static int verify(const char *text, const char *name, const char **body_end, char *err, size_t err_len)
{
    return ms_ckpt_verify(text, name, MAGIC, "multisteer GA checkpoint", MS_CKPT_VERSION,
                          "; version 1 has no checksum: resume it with the multisteer that wrote it, or rerun",
                          body_end, err, err_len);
}

/* Iterate the body lines between the version line and the "end" line. */
typedef struct {
    const char *pos, *end;
    int lineno;
    char line[LINE_MAX_CHARS];
} body_iter;

/* 1 with the next line in it->line, 0 at the end, -1 (line too long) with err. */
static int next_body_line(body_iter *it, const char *name, char *err, size_t err_len)
{
    if (it->pos >= it->end)
        return 0;
    const char *nl = memchr(it->pos, '\n', (size_t)(it->end - it->pos));
    const size_t len = nl ? (size_t)(nl - it->pos) : (size_t)(it->end - it->pos);
    it->lineno++;
    if (len >= sizeof it->line) {
        ms_text_errf(err, err_len, "%s:%d: line longer than %zu characters", name, it->lineno, sizeof it->line - 1);
        return -1;
    }
    memcpy(it->line, it->pos, len);
    it->line[len] = '\0';
    it->pos += len + (nl ? 1 : 0);
    return 1;
}

static void body_start(body_iter *it, const char *text, const char *end)
{
    const char *nl = strchr(text, '\n');
    it->pos = nl + 1;   /* verify() found the first line */
    it->end = end;
    it->lineno = 1;
}

int ms_ckpt_parse_header(const char *text, const char *name, ms_ckpt_header *h, char *err, size_t err_len)
{
    memset(h, 0, sizeof *h);
    ms_ga_settings_default(&h->set);
    const char *end;
    if (verify(text, name, &end, err, err_len))
        return -1;
    body_iter it;
    body_start(&it, text, end);
    char *w[MAXW];
    int got;
    unsigned char seen[R_COUNT] = {0};
    ms_ga_settings *s = &h->set;
    while ((got = next_body_line(&it, name, err, err_len)) > 0) {
        /* an extra's value is the rest of its line as written ("extra KEY VALUE",
         * single blanks around KEY; blanks inside VALUE kept) */
        const char *raw_value = NULL;
        char raw[LINE_MAX_CHARS];
        if (!strncmp(it.line, "extra ", 6)) {
            memcpy(raw, it.line, strlen(it.line) + 1);   /* fits: the same size as the line */
            char *sp = strchr(raw + 6, ' ');
            if (sp && sp > raw + 6) {
                *sp = '\0';   /* raw + 6: the key as written */
                raw_value = sp + 1;
            }
        }
        const int nw = split(it.line, w, MAXW);
        if (nw == 0)
            continue;
        if (nw < 0 && !raw_value) {
            ms_text_errf(err, err_len, "%s:%d: too many fields", name, it.lineno);
            return -1;
        }
        const char *k = w[0];
        const int r = record_of(k);
        if (r >= 0 && seen[r]) {
            ms_text_errf(err, err_len, "%s:%d: record '%s' given twice", name, it.lineno, k);
            return -1;
        }
        if (r >= 0)
            seen[r] = 1;
        int bad = 0;
        switch (r) {
        case R_PROBLEM:
            bad = nw != 2 || strlen(w[1]) >= sizeof h->problem;
            if (!bad)
                memcpy(h->problem, w[1], strlen(w[1]) + 1);
            break;
        case R_N_GENES: bad = nw != 2 || parse_u32(w[1], 1, MS_GA_MAX_GENES, &h->n_genes); break;
        case R_POP: bad = nw != 2 || parse_u32(w[1], 4, MS_GA_MAX_POP, &s->pop); break;
        case R_N_ELITE: bad = nw != 2 || parse_u32(w[1], 0, MS_GA_MAX_POP, &s->n_elite); break;
        case R_SELECTION: bad = nw != 2 || !ms_ga_selection_parse(w[1], &s->selection); break;
        case R_PAIRING: bad = nw != 2 || !ms_ga_pairing_parse(w[1], &s->pairing); break;
        case R_MATING: bad = nw != 2 || !ms_ga_mating_parse(w[1], &s->mating); break;
        case R_MUTATION: bad = nw != 2 || !ms_ga_mutation_parse(w[1], &s->mutation); break;
        case R_MUTATION_RATE: bad = nw != 2 || parse_u32(w[1], 0, MS_GA_MAX_GENES, &s->mutation_rate); break;
        case R_TOURNAMENT: bad = nw != 2 || parse_u32(w[1], 2, MS_GA_MAX_POP, &s->tournament_size); break;
        case R_SBX_ETA:
            bad = nw != 2 || ms_ckpt_hex(w[1], 0, 0, &s->sbx_eta) || !(s->sbx_eta > 0.0 && s->sbx_eta <= 1e6);
            break;
        case R_PM_ETA:
            bad = nw != 2 || ms_ckpt_hex(w[1], 0, 0, &s->pm_eta) || !(s->pm_eta > 0.0 && s->pm_eta <= 1e6);
            break;
        case R_MAX_GEN: bad = nw != 2 || parse_u32(w[1], 1, 1000000u, &s->max_gen); break;
        case R_STALL_GEN: bad = nw != 2 || parse_u32(w[1], 0, 1000000u, &s->stall_gen); break;
        case R_AVG_TARGET:
        case R_BEST_TARGET: {
            uint32_t use = 0;
            double v = 0.0;
            bad = nw != 3 || parse_u32(w[1], 0, 1, &use) || ms_ckpt_hex(w[2], 0, 0, &v) || fabs(v) > 1e300;
            if (!bad && r == R_AVG_TARGET) {
                s->use_avg_target = use != 0;
                s->avg_target = v;
            } else if (!bad) {
                s->use_best_target = use != 0;
                s->best_target = v;
            }
            break;
        }
        case R_SEED: bad = nw != 2 || parse_u64(w[1], &s->seed); break;
        case R_GENERATION: bad = nw != 2 || parse_u32(w[1], 0, 1000000u, &h->generation); break;
        case R_EVALUATIONS:
        case R_LAST_IMPROVEMENT:
        case R_BEST_EVER:
        case R_RNG:
            break;   /* state records: read by ms_ckpt_parse_state */
        default:
            if (!strcmp(k, "extra")) {
                const size_t lv = raw_value ? strlen(raw_value) : 0;
                if (lv == 0 || strcmp(raw + 6, w[1]) || raw_value[0] == ' ' || raw_value[lv - 1] == ' ' || h->n_extra >= MS_CKPT_MAX_EXTRA ||
                    strlen(w[1]) >= sizeof h->extra[0].key || lv >= sizeof h->extra[0].value || strchr(raw_value, '\r') ||
                    strchr(raw_value, '\t')) {
                    bad = 1;   /* no value, a blank at an end, too many or too long: never cut */
                    break;
                }
                for (uint32_t i = 0; i < h->n_extra; i++)
                    if (!strcmp(h->extra[i].key, w[1])) {
                        ms_text_errf(err, err_len, "%s:%d: extra '%s' given twice", name, it.lineno, w[1]);
                        return -1;
                    }
                ms_ckpt_kv *kv = &h->extra[h->n_extra++];
                memcpy(kv->key, w[1], strlen(w[1]) + 1);
                memcpy(kv->value, raw_value, lv + 1);
            } else if (strcmp(k, "hist") && strcmp(k, "ind")) {
                bad = 1;
            }
        }
        if (bad) {
            ms_text_errf(err, err_len, "%s:%d: bad record '%s' (wrong value or field count)", name, it.lineno, k);
            return -1;
        }
    }
    if (got < 0)
        return -1;
    for (int r = 0; r < R_COUNT; r++)
        if (!seen[r]) {
            ms_text_errf(err, err_len, "%s: record '%s' missing", name, record_name[r]);
            return -1;
        }
    if (s->n_elite >= s->pop / 2u || s->mutation_rate > h->n_genes || h->generation > s->max_gen) {
        ms_text_errf(err, err_len, "%s: inconsistent header (pop %u, n_elite %u, n_genes %u, mutation_rate %u, "
                           "generation %u, max_gen %u)",
             name, s->pop, s->n_elite, h->n_genes, s->mutation_rate, h->generation, s->max_gen);
        return -1;
    }
    return 0;
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

int ms_ckpt_parse_state(const char *text, const char *name, ms_ga *ga, char *err, size_t err_len)
{
    ms_ckpt_header h;
    if (ms_ckpt_parse_header(text, name, &h, err, err_len))
        return -1;
    const ms_ga_settings *gs = &ga->set;
    const uint32_t P = gs->pop, n = ga->prob.n_genes;
    if (h.n_genes != n || h.set.pop != P || h.set.n_elite != gs->n_elite || h.set.seed != gs->seed ||
        h.set.selection != gs->selection || h.set.pairing != gs->pairing || h.set.mating != gs->mating ||
        h.set.mutation != gs->mutation || h.set.mutation_rate != gs->mutation_rate ||
        h.generation > gs->max_gen || gs->max_gen < h.set.max_gen) {
        ms_text_errf(err, err_len, "%s: checkpoint does not match the run (n_genes/pop/operators/seed/max_gen)", name);
        return -1;
    }
    const char *end;
    (void)verify(text, name, &end, NULL, 0);   /* passed in the header read */
    body_iter it;
    body_start(&it, text, end);
    char *w[MAXW];
    int got;
    uint32_t n_ind = 0, n_hist = 0, have = 0;
    ga->generation = h.generation;
    const uint64_t per_gen = (uint64_t)(P - gs->n_elite);
    while ((got = next_body_line(&it, name, err, err_len)) > 0) {
        const int nw = split(it.line, w, MAXW);
        if (nw <= 0)
            continue;   /* too many fields: refused by the header read */
        const char *k = w[0];
        int bad = 0;
        if (!strcmp(k, "evaluations")) {
            bad = nw != 2 || parse_u64(w[1], &ga->evaluations) ||
                  ga->evaluations != P + per_gen * h.generation;
            have |= 1u;
        } else if (!strcmp(k, "last_improvement")) {
            bad = nw != 2 || parse_u32(w[1], 0, h.generation, &ga->last_improvement);
            have |= 2u;
        } else if (!strcmp(k, "best_ever")) {
            bad = nw != 3 || parse_fitness(w[1], &ga->best_ever.fitness) ||
                  parse_violation(w[2], &ga->best_ever.violation);
            have |= 4u;
        } else if (!strcmp(k, "rng")) {
            uint32_t sp = 0;
            bad = nw != 7;
            for (int i = 0; i < 4 && !bad; i++)
                bad = parse_u64(w[1 + i], &ga->rng.s[i]);
            bad = bad || parse_u32(w[5], 0, 1, &sp) || ms_ckpt_hex(w[6], 0, 0, &ga->rng.spare);
            ga->rng.have_spare = sp != 0;
            if ((ga->rng.s[0] | ga->rng.s[1] | ga->rng.s[2] | ga->rng.s[3]) == 0)
                bad = 1;
            have |= 8u;
        } else if (!strcmp(k, "hist")) {
            uint32_t g = 0;
            bad = nw != 6 || parse_u32(w[1], n_hist, n_hist, &g) || g > h.generation;
            if (!bad) {
                ms_ga_gen_stats *st = &ga->hist[g];
                bad = parse_fitness(w[2], &st->best) || parse_violation(w[3], &st->best_violation) ||
                      parse_fitness(w[4], &st->average) || parse_u64(w[5], &st->evaluations) ||
                      st->evaluations != P + per_gen * g;
                n_hist++;
            }
        } else if (!strcmp(k, "ind")) {
            uint32_t slot = 0;
            bad = nw != (int)n + 4 || n_ind >= P || parse_u32(w[1], n_ind, n_ind, &slot);
            if (!bad) {
                bad = parse_fitness(w[2], &ga->res[slot].fitness) || parse_violation(w[3], &ga->res[slot].violation);
                double *x = ga->genes + (size_t)slot * n;
                for (uint32_t j = 0; j < n && !bad; j++) {
                    /* inside the bounds and on the grid: exactly what the GA itself produces */
                    bad = ms_ckpt_hex(w[4 + j], 0, 0, &x[j]) || ms_ga_snap(&ga->prob, j, x[j]) != x[j];
                    if (bad) {
                        ms_text_errf(err, err_len, "%s:%d: individual %u gene %u = %s is outside the problem's "
                                           "bounds [%g, %g] or off its grid",
                             name, it.lineno, slot, j, w[4 + j], ga->prob.lo[j], ga->prob.hi[j]);
                        return -1;
                    }
                }
                n_ind++;
            }
        }
        if (bad) {
            ms_text_errf(err, err_len, "%s:%d: bad record '%s' (value out of range or inconsistent)", name, it.lineno, k);
            return -1;
        }
    }
    if (got < 0)
        return -1;
    if (have != 15u || n_ind != P || n_hist != h.generation + 1u) {
        ms_text_errf(err, err_len, "%s: incomplete state (%u of %u individuals, %u of %u generations)", name, n_ind, P,
             n_hist, h.generation + 1u);
        return -1;
    }
    /* the population is ranked, and the last generation's statistics are its own */
    for (uint32_t i = 1; i < P; i++)
        if (ms_ga_eval_cmp(&ga->res[i - 1], &ga->res[i]) > 0) {
            ms_text_errf(err, err_len, "%s: individuals %u and %u are not in rank order", name, i - 1, i);
            return -1;
        }
    double sum = 0.0;
    uint32_t cnt = 0;
    for (uint32_t i = 0; i < P; i++)
        if (isfinite(ga->res[i].fitness)) {
            sum += ga->res[i].fitness;
            cnt++;
        }
    const ms_ga_gen_stats *last = &ga->hist[h.generation];
    if (!same_bits(last->best, ga->res[0].fitness) || !same_bits(last->best_violation, ga->res[0].violation) ||
        !same_bits(last->average, cnt ? sum / (double)cnt : -INFINITY)) {
        ms_text_errf(err, err_len, "%s: the statistics of generation %u do not match its population", name, h.generation);
        return -1;
    }
    /* with elitism the best never gets worse, and the best ever is the best */
    const int elite = gs->n_elite >= 1;
    for (uint32_t g = 1; elite && g <= h.generation; g++) {
        const ms_ga_eval a = {ga->hist[g - 1].best, ga->hist[g - 1].best_violation};
        const ms_ga_eval b = {ga->hist[g].best, ga->hist[g].best_violation};
        if (ms_ga_eval_cmp(&b, &a) > 0) {
            ms_text_errf(err, err_len, "%s: the best of generation %u is worse than that of %u (elitism)", name, g, g - 1);
            return -1;
        }
    }
    const int c = ms_ga_eval_cmp(&ga->best_ever, &ga->res[0]);
    if (elite ? c != 0 : c > 0) {
        ms_text_errf(err, err_len, "%s: best_ever does not match the population", name);
        return -1;
    }
    ga->started = true;
    ga->term = ms_ga_check_termination(ga);
    return 0;
}

char *ms_ckpt_read_text(const char *path, char *vis, size_t vis_len, char *err, size_t err_len)
{
    ms_text_visible(path, vis, vis_len);
    return ms_read_text_file_max(path, MS_CKPT_MAX_BYTES, err, err_len);
}

int ms_ckpt_read_header(const char *path, ms_ckpt_header *h, char *err, size_t err_len)
{
    char vis[512];
    char *text = ms_ckpt_read_text(path, vis, sizeof vis, err, err_len);
    if (!text) {
        memset(h, 0, sizeof *h);
        return -1;
    }
    const int rc = ms_ckpt_parse_header(text, vis, h, err, err_len);
    free(text);
    return rc;
}

int ms_ckpt_read_state(const char *path, ms_ga *ga, char *err, size_t err_len)
{
    char vis[512];
    char *text = ms_ckpt_read_text(path, vis, sizeof vis, err, err_len);
    if (!text)
        return -1;
    const int rc = ms_ckpt_parse_state(text, vis, ga, err, err_len);
    free(text);
    return rc;
}

const char *ms_ckpt_extra(const ms_ckpt_header *h, const char *key)
{
    for (uint32_t i = 0; i < h->n_extra; i++)
        if (!strcmp(h->extra[i].key, key))
            return h->extra[i].value;
    return NULL;
}

int ms_ckpt_extra_number(const ms_ckpt_header *h, const char *key, double lo, double hi, double *v, char *err,
                         size_t err_len)
{
    const char *s = ms_ckpt_extra(h, key);
    if (!s)
        return 1;
    double x;
    if (ms_text_number(s, &x) || !(x >= lo && x <= hi)) {
        ms_text_errf(err, err_len, "checkpoint extra %s = '%s' (allowed: a number in %g .. %g)", key, s, lo, hi);
        return -1;
    }
    *v = x;
    return 0;
}

int ms_ckpt_extra_uint(const ms_ckpt_header *h, const char *key, uint64_t lo, uint64_t hi, uint64_t *v,
                       char *err, size_t err_len)
{
    const char *s = ms_ckpt_extra(h, key);
    if (!s)
        return 1;
    if (ms_text_uint(s, lo, hi, v)) {
        ms_text_errf(err, err_len, "checkpoint extra %s = '%s' (allowed: an integer in %" PRIu64 " .. %" PRIu64 ")", key, s,
             lo, hi);
        return -1;
    }
    return 0;
}
