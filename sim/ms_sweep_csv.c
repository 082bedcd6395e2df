/* ms_sweep_csv.c - the reader of sweep.csv for steeropt front --sweep (see ms_sweep_csv.h). */
#include "ms_sweep_csv.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ms_prob_turn.h"
#include "ms_textfile.h"

#define COLS 14
#define COLUMNS "b1,radius_mm,max_slip_deg,fitness,dlc_cost_mm,dlc_passed,L1,L2,L3,L4,R1,R2,R3,R4"

/* The name of column k (0-based) of COLUMNS. */
static const char *column(int k)
{
    static const char *const names[COLS] = { "b1", "radius_mm", "max_slip_deg", "fitness", "dlc_cost_mm",
                                             "dlc_passed", "L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4" };
    return k >= 0 && k < COLS ? names[k] : "?";
}

int ms_sweep_csv_parse(const char *text, const char *name, const ms_ga_problem *turn, ms_sweep_config *out,
                       uint32_t max, uint32_t *n, char *err, size_t en)
{
    *n = 0;
    if (turn->n_genes != MS_SWEEP_CSV_GENES)
        return ms_text_errf(err, en, "%s: the turning problem has %u genes, not 8", name, turn->n_genes);
    const char *pos = text;
    char line[1024];
    int lineno = 0, r;
    while ((r = ms_text_next_line(&pos, line, sizeof line)) != 0) {
        lineno++;
        if (r < 0)
            return ms_text_errf(err, en, "%s:%d: line too long (at most %zu bytes)", name, lineno, sizeof line - 1);
        if (lineno == 1 && strncmp(line, "b1,radius_mm,max_slip_deg,", 26))
            return ms_text_errf(err, en, "%s:%d: not a steeropt sweep.csv (its header is b1,radius_mm,max_slip_deg,...)",
                                name, lineno);
        if (lineno == 1 || !ms_text_trim(line)[0])
            continue;
        if (*n >= max)
            return ms_text_errf(err, en, "%s:%d: more than %u configurations (allowed: at most %u rows)", name, lineno,
                                max, max);
        /* 14 columns, each a number (named by the header's column) */
        double v[COLS];
        int nv = 0;
        for (char *c = line, *next; c; c = next, nv++) {
            next = strchr(c, ',');
            if (next)
                *next++ = '\0';
            char vis[80];
            if (nv >= COLS)
                return ms_text_errf(err, en, "%s:%d: more than %d values (allowed: the 14 columns %s)", name, lineno,
                                    COLS, COLUMNS);
            if (ms_text_number(ms_text_trim(c), &v[nv]))
                return ms_text_errf(err, en, "%s:%d: %s = '%s' is not a number (allowed: a decimal number)", name,
                                    lineno, column(nv), ms_text_visible(ms_text_trim(c), vis, sizeof vis));
        }
        if (nv != COLS)
            return ms_text_errf(err, en, "%s:%d: %d values (allowed: the 14 columns %s)", name, lineno, nv, COLUMNS);
        if (!(v[0] >= 0.0 && v[0] <= 1.0))
            return ms_text_errf(err, en, "%s:%d: b1 = %g is not allowed (allowed: 0 .. 1)", name, lineno, v[0]);
        ms_sweep_config *m = &out[*n];
        m->b1 = v[0];
        for (unsigned k = 0; k < MS_SWEEP_CSV_GENES; k++) {
            m->genes[k] = ms_ga_snap(turn, k, v[6 + k]);
            if (fabs(m->genes[k] - v[6 + k]) > 1e-9)
                return ms_text_errf(err, en, "%s:%d: %s = %g is not allowed (allowed: %g .. %g on the %g deg grid)", name,
                                    lineno, ms_turn_gene_name(k), v[6 + k], turn->lo[k], turn->hi[k],
                                    turn->grid ? turn->grid[k] : 0.0);
        }
        (*n)++;
    }
    if (*n == 0)
        return ms_text_errf(err, en, "%s: no configuration in it", name);
    return 0;
}

int ms_sweep_csv_read(const char *path, const ms_ga_problem *turn, ms_sweep_config *out, uint32_t max, uint32_t *n,
                      char *err, size_t en)
{
    *n = 0;
    char *text = ms_read_text_file(path, err, en);
    if (!text)
        return -1;
    char vis[512];
    const int rc = ms_sweep_csv_parse(text, ms_text_visible(path, vis, sizeof vis), turn, out, max, n, err, en);
    free(text);
    return rc;
}
