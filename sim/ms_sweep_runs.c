/* ms_sweep_runs.c - the reader of sweep_runs.txt (see ms_sweep_runs.h). */
#include "ms_sweep_runs.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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

/* Split s at single spaces into w[max]: the count, or max + 1 when there are more words. */
static int words(char *s, char **w, int max)
{
    int n = 0;
    char *save = NULL;
    for (char *t = strtok_r(s, " ", &save); t; t = strtok_r(NULL, " ", &save)) {
        if (n == max)
            return max + 1;
        w[n++] = t;
    }
    return n;
}

static int get_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *v)
{
    uint64_t x;
    if (!s || ms_text_uint(s, lo, hi, &x))
        return -1;
    *v = (uint32_t)x;
    return 0;
}

/* One "run" record (the whole line) into runs/done; 0, or -1 with err. */
static int parse_run(char *line, const char *name, int lineno, const ms_shard *sh, int n_biases, ms_sweep_run *runs,
                     int *done, char *err, size_t en)
{
    char *w[16];
    const int nw = words(line, w, 15);
    if (nw != 15)
        return ms_text_errf(err, en, "%s:%d: a run record of %d fields (allowed: run B RADIUS SLIP FITNESS COST "
                            "PASSED and 8 angles, 15 fields)", name, lineno, nw > 15 ? 16 : nw);
    char allowed[96];
    uint32_t b = 0, passed = 0;
    snprintf(allowed, sizeof allowed, "a bias 1 .. %d of this sweep", n_biases);
    if (n_biases < 1 || get_u32(w[1], 1, (uint32_t)n_biases, &b))
        return bad(err, en, name, lineno, "run bias", w[1], allowed);
    if (!ms_shard_owns(sh, b - 1u)) {
        snprintf(allowed, sizeof allowed, "a bias of shard %" PRIu32 "/%" PRIu32, sh->index, sh->count);
        return bad(err, en, name, lineno, "run bias", w[1], allowed);
    }
    if (done[b - 1u])
        return ms_text_errf(err, en, "%s:%d: bias %" PRIu32 " is run twice (in this file or by another shard)", name,
                            lineno, b);
    ms_sweep_run r;
    if (ms_ckpt_hex(w[2], 0, 0, &r.radius_mm))
        return bad(err, en, name, lineno, "radius_mm", w[2], "a finite hex float");
    if (ms_ckpt_hex(w[3], 0, 0, &r.max_slip_deg))
        return bad(err, en, name, lineno, "max_slip_deg", w[3], "a finite hex float");
    if (ms_ckpt_hex(w[4], 1, 0, &r.fitness))
        return bad(err, en, name, lineno, "fitness", w[4], "a finite hex float or -inf");
    if (!strcmp(w[5], "nan") || !strcmp(w[5], "-nan"))
        r.dlc_cost_mm = NAN;   /* the lane change could not run */
    else if (ms_ckpt_hex(w[5], 0, 0, &r.dlc_cost_mm))
        return bad(err, en, name, lineno, "dlc_cost_mm", w[5], "a finite hex float or nan");
    if (get_u32(w[6], 0, 1, &passed))
        return bad(err, en, name, lineno, "dlc_passed", w[6], "0 or 1");
    r.dlc_passed = (int)passed;
    for (int k = 0; k < 8; k++)
        if (ms_ckpt_hex(w[7 + k], 0, 0, &r.genes[k]))
            return bad(err, en, name, lineno, "angle", w[7 + k], "a finite hex float");
    runs[b - 1u] = r;
    done[b - 1u] = 1;
    return 0;
}

int ms_sweep_runs_parse(const char *text, const char *name, int header_only, char *hdr, size_t hdr_cap, ms_shard *sh,
                        int n_biases, ms_sweep_run *runs, int *done, char *err, size_t en)
{
    const char *pos = text;
    char line[2048];
    int lineno = 0, r, have_shard = 0, have_end = 0;
    hdr[0] = '\0';
    while ((r = ms_text_next_line(&pos, line, sizeof line)) != 0) {
        lineno++;
        if (r < 0)
            return ms_text_errf(err, en, "%s:%d: a line longer than %zu bytes", name, lineno, sizeof line - 1);
        if (have_end)
            return ms_text_errf(err, en, "%s:%d: a record after 'end'", name, lineno);
        if (lineno == 1) {
            if (strcmp(line, MS_SWEEP_RUNS_MAGIC))
                return ms_text_errf(err, en, "%s:1: not a steeropt sweep_runs.txt (its first line is '%s')", name,
                                    MS_SWEEP_RUNS_MAGIC);
        } else if (!have_shard && strncmp(line, "shard ", 6)) {
            const size_t l = strlen(hdr);
            if (l + strlen(line) + 2 > hdr_cap)
                return ms_text_errf(err, en, "%s:%d: the header is longer than %zu bytes", name, lineno, hdr_cap - 1);
            snprintf(hdr + l, hdr_cap - l, "%s\n", line);
        } else if (!have_shard) {
            if (ms_shard_parse(line + 6, sh))
                return bad(err, en, name, lineno, "shard", line + 6, "I/N with 1 <= I <= N <= 4096");
            have_shard = 1;
        } else if (header_only) {
            continue;
        } else if (!strcmp(line, "end")) {
            have_end = 1;
        } else if (!strncmp(line, "run ", 4)) {
            if (parse_run(line, name, lineno, sh, n_biases, runs, done, err, en))
                return -1;
        } else {
            char vis[60];
            return ms_text_errf(err, en, "%s:%d: record '%s' is not allowed (allowed: run, end)", name, lineno,
                                ms_text_visible(line, vis, sizeof vis));
        }
    }
    if (!have_shard || (!header_only && !have_end))
        return ms_text_errf(err, en, "%s: truncated (no %s record)", name, have_shard ? "'end'" : "'shard'");
    return 0;
}

int ms_sweep_runs_read(const char *path, int header_only, char *hdr, size_t hdr_cap, ms_shard *sh, int n_biases,
                       ms_sweep_run *runs, int *done, char *err, size_t en)
{
    char *text = ms_read_text_file(path, err, en);
    if (!text)
        return -1;
    char vis[512];
    const int rc = ms_sweep_runs_parse(text, ms_text_visible(path, vis, sizeof vis), header_only, hdr, hdr_cap, sh,
                                       n_biases, runs, done, err, en);
    free(text);
    return rc;
}

/* The next header line (its line end dropped) into line[cap]; the key must be key. */
static int next_hdr(const char **pos, char *line, size_t cap, const char *key, const char *name, int lineno,
                    char *err, size_t en)
{
    const int r = ms_text_next_line(pos, line, cap);
    const size_t kl = strlen(key);
    if (r <= 0 || strncmp(line, key, kl) || line[kl] != ' ')
        return ms_text_errf(err, en, "%s:%d: the header's '%s' line is missing (the header is vehicle, ga, seeds, "
                            "lane_basis, dlc_gens, dlc_b1, biases)", name, lineno, key);
    return 0;
}

int ms_sweep_runs_settings(const char *hdr, const char *name, ms_sweep_settings *st, char *err, size_t en)
{
    memset(st, 0, sizeof *st);
    ms_ga_settings_default(&st->ga);
    const char *pos = hdr;
    char line[MS_SWEEP_VEHICLE_MAX + 16];
    char *w[40];
    int ln = 2;
    /* vehicle: the rest of the line, whole */
    if (next_hdr(&pos, line, sizeof line, "vehicle", name, ln, err, en))
        return -1;
    const char *veh = line + 8;
    if (!veh[0] || strlen(veh) >= sizeof st->vehicle)
        return ms_text_errf(err, en, "%s:%d: vehicle: a path of 1 .. %zu bytes or builtin", name, ln,
                            sizeof st->vehicle - 1);
    memcpy(st->vehicle, veh, strlen(veh) + 1);
    /* ga: the GA settings of every bias's run */
    if (next_hdr(&pos, line, sizeof line, "ga", name, ++ln, err, en))
        return -1;
    if (words(line, w, 18) != 18)
        return ms_text_errf(err, en, "%s:%d: the ga line needs 17 values", name, ln);
    ms_ga_settings *g = &st->ga;
    uint32_t avg = 0, best = 0;
    if (get_u32(w[1], 4, MS_GA_MAX_POP, &g->pop))
        return bad(err, en, name, ln, "ga pop", w[1], "4 .. 4096");
    if (!ms_ga_selection_parse(w[2], &g->selection))
        return bad(err, en, name, ln, "ga selection", w[2], "a selection name");
    if (!ms_ga_pairing_parse(w[3], &g->pairing))
        return bad(err, en, name, ln, "ga pairing", w[3], "a pairing name");
    if (!ms_ga_mating_parse(w[4], &g->mating))
        return bad(err, en, name, ln, "ga mating", w[4], "a mating name");
    if (!ms_ga_mutation_parse(w[5], &g->mutation))
        return bad(err, en, name, ln, "ga mutation", w[5], "a mutation name");
    static const char *const uname[5] = { "ga mutation_rate", "ga elite", "ga tournament", "ga max_gen",
                                          "ga stall_gen" };
    uint32_t *const uf[5] = { &g->mutation_rate, &g->n_elite, &g->tournament_size, &g->max_gen, &g->stall_gen };
    for (int k = 0; k < 5; k++)
        if (get_u32(w[6 + k], 0, UINT32_MAX, uf[k]))
            return bad(err, en, name, ln, uname[k], w[6 + k], "a decimal count");
    if (get_u32(w[11], 0, 1, &avg))
        return bad(err, en, name, ln, "ga use_avg_target", w[11], "0 or 1");
    if (ms_ckpt_hex(w[12], 0, 0, &g->avg_target))
        return bad(err, en, name, ln, "ga avg_target", w[12], "a finite hex float");
    if (get_u32(w[13], 0, 1, &best))
        return bad(err, en, name, ln, "ga use_best_target", w[13], "0 or 1");
    if (ms_ckpt_hex(w[14], 0, 0, &g->best_target))
        return bad(err, en, name, ln, "ga best_target", w[14], "a finite hex float");
    if (ms_ckpt_hex(w[15], 0, 0, &g->sbx_eta))
        return bad(err, en, name, ln, "ga sbx_eta", w[15], "a finite hex float");
    if (ms_ckpt_hex(w[16], 0, 0, &g->pm_eta))
        return bad(err, en, name, ln, "ga pm_eta", w[16], "a finite hex float");
    if (ms_text_uint(w[17], 0, UINT64_MAX, &g->seed))
        return bad(err, en, name, ln, "ga seed", w[17], "a decimal integer");
    g->use_avg_target = avg != 0;
    g->use_best_target = best != 0;
    /* seeds, lane_basis, dlc_gens, dlc_b1 */
    if (next_hdr(&pos, line, sizeof line, "seeds", name, ++ln, err, en))
        return -1;
    if (ms_text_uint(line + 6, 1, UINT64_MAX, &st->seeds))
        return bad(err, en, name, ln, "seeds", line + 6, "a count >= 1");
    if (next_hdr(&pos, line, sizeof line, "lane_basis", name, ++ln, err, en))
        return -1;
    if (strcmp(line + 11, "width") && strcmp(line + 11, "track"))
        return bad(err, en, name, ln, "lane_basis", line + 11, "width, track");
    st->lane_track = !strcmp(line + 11, "track");
    if (next_hdr(&pos, line, sizeof line, "dlc_gens", name, ++ln, err, en))
        return -1;
    if (ms_text_uint(line + 9, 0, UINT64_MAX, &st->dlc_gens))
        return bad(err, en, name, ln, "dlc_gens", line + 9, "a decimal count");
    if (next_hdr(&pos, line, sizeof line, "dlc_b1", name, ++ln, err, en))
        return -1;
    uint32_t given = 0;
    if (words(line, w, 3) != 3 || get_u32(w[1], 0, 1, &given) || ms_ckpt_hex(w[2], 0, 0, &st->dlc_b1))
        return bad(err, en, name, ln, "dlc_b1", line + 7, "0|1 and a finite hex float");
    st->dlc_b1_given = given != 0;
    /* biases N B1 .. BN */
    if (next_hdr(&pos, line, sizeof line, "biases", name, ++ln, err, en))
        return -1;
    const int nw = words(line, w, MS_SWEEP_MAX_BIASES + 2);
    uint32_t nb = 0;
    if (nw < 2 || get_u32(w[1], 1, MS_SWEEP_MAX_BIASES, &nb))
        return bad(err, en, name, ln, "biases", nw >= 2 ? w[1] : "", "a count 1 .. 32");
    if ((uint32_t)nw != nb + 2u)
        return ms_text_errf(err, en, "%s:%d: biases = %" PRIu32 " needs exactly %" PRIu32 " values after it", name, ln,
                            nb, nb);
    for (uint32_t b = 0; b < nb; b++)
        if (ms_ckpt_hex(w[2 + b], 0, 0, &st->b1[b]) || !(st->b1[b] >= 0.0 && st->b1[b] <= 1.0))
            return bad(err, en, name, ln, "bias", w[2 + b], "a hex float in 0 .. 1");
    st->n_biases = (int)nb;
    if (*pos)
        return ms_text_errf(err, en, "%s:%d: a header line after biases (the header is vehicle, ga, seeds, "
                            "lane_basis, dlc_gens, dlc_b1, biases)", name, ln + 1);
    return 0;
}
