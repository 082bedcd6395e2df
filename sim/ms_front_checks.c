/* ms_front_checks.c - the reader of front_checks.txt (see ms_front_checks.h). */
#include "ms_front_checks.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_ckpt.h"
#include "ms_textfile.h"

/* "name:line: field = 'value' is not allowed (allowed: what)"; -1. */
static int bad(char *err, size_t en, const char *name, int line, const char *field, const char *value,
               const char *allowed)
{
    char vis[80];
    return ms_text_errf(err, en, "%s:%d: %s = '%s' is not allowed (allowed: %s)", name, line, field,
                        ms_text_visible(value ? value : "", vis, sizeof vis), allowed);
}

/* A decimal integer (digits only) in lo..hi. */
static int get_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *v)
{
    uint64_t x;
    if (ms_text_uint(s, lo, hi, &x))
        return -1;
    *v = (uint32_t)x;
    return 0;
}

/* 16 lower-case hex digits (the FNV-1a 64 as the writer prints it). */
static int get_hash(const char *s, uint64_t *v)
{
    if (strlen(s) != 16)
        return -1;
    uint64_t h = 0;
    for (int i = 0; i < 16; i++) {
        const char c = s[i];
        const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
        if (d < 0)
            return -1;
        h = h << 4 | (uint64_t)d;
    }
    *v = h;
    return 0;
}

enum { H_FRONT = 1, H_BUDGET = 2, H_MARGIN = 4, H_SHARD = 8, H_POINTS = 16, H_ALL = 31 };

/* One "check" record (w[0..19]) into *res and *k; 0, or -1 with err. */
static int parse_check(char **w, const char *name, int line, const ms_front_checks_study *st, uint32_t *k,
                       ms_dlc_search_result *res, char *err, size_t en)
{
    char allowed[96];
    uint32_t passed = 0, refined = 0, ng = 0;
    memset(res, 0, sizeof *res);
    snprintf(allowed, sizeof allowed, "a point 1 .. %" PRIu32, st->n_front);
    if (st->n_front < 1 || get_u32(w[1], 1, st->n_front, k))
        return bad(err, en, name, line, "check point", w[1], allowed);
    if (get_u32(w[2], 0, 1, &passed))
        return bad(err, en, name, line, "passed", w[2], "0 or 1");
    if (ms_ckpt_hex(w[3], 0, 0, &res->cost_mm) || !(res->cost_mm >= 0.0))
        return bad(err, en, name, line, "cost_mm", w[3], "a hex float >= 0");
    snprintf(allowed, sizeof allowed, "0 .. %" PRIu64 " (the budget)", st->dlc_budget);
    const uint32_t cap = st->dlc_budget > UINT32_MAX ? UINT32_MAX : (uint32_t)st->dlc_budget;
    if (get_u32(w[4], 0, cap, &res->evaluations))
        return bad(err, en, name, line, "evaluations", w[4], allowed);
    if (get_u32(w[5], 0, UINT32_MAX, &res->ga_generations))
        return bad(err, en, name, line, "ga_generations", w[5], "a count");
    if (get_u32(w[6], 0, cap, &res->ga_evaluations))
        return bad(err, en, name, line, "ga_evaluations", w[6], allowed);
    if (!ms_ga_termination_parse(w[7], &res->ga_term))
        return bad(err, en, name, line, "ga_termination", w[7], "a GA termination name");
    if (ms_ckpt_hex(w[8], 0, 0, &res->ga_cost_mm))
        return bad(err, en, name, line, "ga_cost_mm", w[8], "a finite hex float");
    if (get_u32(w[9], 0, 1, &refined))
        return bad(err, en, name, line, "refined", w[9], "0 or 1");
    if (get_u32(w[10], 0, cap, &res->polish_evaluations))
        return bad(err, en, name, line, "polish_evaluations", w[10], allowed);
    if (get_u32(w[11], MS_DLC_GENES_MAX, MS_DLC_GENES_MAX, &ng))
        return bad(err, en, name, line, "genes", w[11], "8");
    for (unsigned j = 0; j < MS_DLC_GENES_MAX; j++)
        if (ms_ckpt_hex(w[12 + j], 0, 0, &res->genes[j]))
            return bad(err, en, name, line, "gene", w[12 + j], "a finite hex float");
    /* the record's own consistency */
    if (res->evaluations != res->ga_evaluations + res->polish_evaluations)
        return ms_text_errf(err, en, "%s:%d: evaluations = %" PRIu32 " is not allowed (allowed: ga_evaluations + "
                            "polish_evaluations = %" PRIu64 ")", name, line, res->evaluations,
                            (uint64_t)res->ga_evaluations + res->polish_evaluations);
    if (passed == 1 && res->cost_mm != 0.0)
        return bad(err, en, name, line, "passed", w[2], "0 when cost_mm is not 0");
    if (refined == 0 && res->polish_evaluations != 0)
        return bad(err, en, name, line, "polish_evaluations", w[10], "0 when refined is 0");
    res->passed = passed == 1;
    res->refined = refined == 1;
    return 0;
}

int ms_front_checks_parse(char *text, const char *name, const ms_front_checks_study *st, const ms_shard *owner,
                          ms_shard *sh, ms_front_check *chk, char *err, size_t en)
{
    /* the framing and checksum before any record is believed */
    const char *body_end;
    if (ms_ckpt_verify(text, name, MS_FRONT_CHECKS_MAGIC, "steeropt front checks file", MS_FRONT_CHECKS_VERSION,
                       "; version 1 has no checksum: check the points again (steeropt front --out NEW)", &body_end,
                       err, en))
        return -1;
    text[body_end - text] = '\0';
    const char *pos = strchr(text, '\n') + 1;
    char line[2048];
    int lineno = 1, r, hdr = 0;
    while ((r = ms_text_next_line(&pos, line, sizeof line)) != 0) {
        lineno++;
        if (r < 0)
            return ms_text_errf(err, en, "%s:%d: a line longer than %zu bytes", name, lineno, sizeof line - 1);
        char *w[24] = { NULL };
        int nw = 0;
        char *save = NULL;
        for (char *t = strtok_r(line, " ", &save); t && nw < 24; t = strtok_r(NULL, " ", &save))
            w[nw++] = t;
        if (nw == 0)
            return ms_text_errf(err, en, "%s:%d: an empty line (allowed: front, dlc_budget, margin_mm, shard, points, "
                                "check records)", name, lineno);
        const int bit = !strcmp(w[0], "front") ? H_FRONT : !strcmp(w[0], "dlc_budget") ? H_BUDGET :
                        !strcmp(w[0], "margin_mm") ? H_MARGIN : !strcmp(w[0], "shard") ? H_SHARD :
                        !strcmp(w[0], "points") ? H_POINTS : 0;
        if (bit && nw != 2)
            return ms_text_errf(err, en, "%s:%d: record '%s' has %d values (allowed: 1)", name, lineno, w[0], nw - 1);
        if (bit & hdr)
            return ms_text_errf(err, en, "%s:%d: record '%s' given twice", name, lineno, w[0]);
        hdr |= bit;
        char allowed[96];
        if (bit == H_FRONT) {
            uint64_t h = 0;
            if (get_hash(w[1], &h))
                return bad(err, en, name, lineno, "front", w[1], "16 hex digits");
            if (h != st->front_hash)
                return ms_text_errf(err, en, "%s:%d: these checks were made for another front (its checkpoint differs)",
                                    name, lineno);
        } else if (bit == H_BUDGET) {
            uint64_t b = 0;
            snprintf(allowed, sizeof allowed, "%" PRIu64 ", the study's --dlc-budget", st->dlc_budget);
            if (ms_text_uint(w[1], st->dlc_budget, st->dlc_budget, &b))
                return bad(err, en, name, lineno, "dlc_budget", w[1], allowed);
        } else if (bit == H_MARGIN) {
            double m = 0.0;
            snprintf(allowed, sizeof allowed, "%a, the study's --margin", st->margin_mm);
            if (ms_ckpt_hex(w[1], 0, 0, &m) || m != st->margin_mm)
                return bad(err, en, name, lineno, "margin_mm", w[1], allowed);
        } else if (bit == H_SHARD) {
            if (ms_shard_parse(w[1], sh))
                return bad(err, en, name, lineno, "shard", w[1], "I/N with 1 <= I <= N <= 4096");
            if (owner && (sh->index != owner->index || sh->count != owner->count)) {
                snprintf(allowed, sizeof allowed, "%" PRIu32 "/%" PRIu32 ", this run's shard", owner->index,
                         owner->count);
                return bad(err, en, name, lineno, "shard", w[1], allowed);
            }
        } else if (bit == H_POINTS) {
            uint32_t np = 0;
            snprintf(allowed, sizeof allowed, "%" PRIu32 ", the points of the front", st->n_front);
            if (get_u32(w[1], st->n_front, st->n_front, &np))
                return bad(err, en, name, lineno, "points", w[1], allowed);
        } else if (!strcmp(w[0], "check")) {
            if (hdr != H_ALL)
                return ms_text_errf(err, en, "%s:%d: a check record before the front, dlc_budget, margin_mm, shard "
                                    "and points records", name, lineno);
            if (nw != 20)
                return ms_text_errf(err, en, "%s:%d: a check record of %d fields (allowed: 20)", name, lineno, nw);
            uint32_t k = 0;
            ms_dlc_search_result res;
            if (parse_check(w, name, lineno, st, &k, &res, err, en))
                return -1;
            if (owner && !ms_shard_owns(owner, k - 1u))
                return ms_text_errf(err, en, "%s:%d: point %" PRIu32 " is not shard %" PRIu32 "/%" PRIu32 "'s", name,
                                    lineno, k, owner->index, owner->count);
            if (chk[k - 1u].done && owner)
                return ms_text_errf(err, en, "%s:%d: point %" PRIu32 " is checked twice", name, lineno, k);
            if (!chk[k - 1u].done) {
                chk[k - 1u].r = res;
                chk[k - 1u].done = 1;
            }
        } else {
            return bad(err, en, name, lineno, "record", w[0], "front, dlc_budget, margin_mm, shard, points, check");
        }
    }
    if (hdr != H_ALL)
        return ms_text_errf(err, en, "%s: a header record is missing (front, dlc_budget, margin_mm, shard and points "
                            "are needed)", name);
    return 0;
}

int ms_front_checks_read(const char *path, const ms_front_checks_study *st, const ms_shard *owner, ms_shard *sh,
                         ms_front_check *chk, char *err, size_t en)
{
    if (access(path, F_OK) != 0)
        return 1;
    char vis[512];
    char *text = ms_ckpt_read_text(path, vis, sizeof vis, err, en);
    if (!text)
        return -1;
    const int rc = ms_front_checks_parse(text, vis, st, owner, sh, chk, err, en);
    free(text);
    return rc;
}
