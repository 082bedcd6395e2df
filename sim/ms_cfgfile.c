/* ms_cfgfile.c - steering-configuration file reader/writer (format in ms_cfgfile.h). */
#include "ms_cfgfile.h"

#include "ms_atomic_file.h"
#include "ms_steercfg.h"
#include "ms_textfile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const ms_maxangles ms_maxangles_original = {
    4, {-27000, -13700, 13700, 27000, -23000, -8390, 8390, 23000}};


int ms_cfgfile_parse(const char *text, const char *name, ms_maxangles *out, char *err, size_t err_len)
{
    memset(out, 0, sizeof *out);
    int have_format = 0, n_axles = -1;
    int32_t val[2][MS_MAX_AXLES];
    int seen[2][MS_MAX_AXLES] = {{0}};
    int lineno = 0;
    const char *p = text;
    char line[512];
    int got;
    while ((got = ms_text_next_line(&p, line, sizeof line)) != 0) {
        lineno++;
        if (got < 0) {
            ms_text_errf(err, err_len, "%s:%d: line longer than %zu characters", name, lineno, sizeof line - 1);
            return -1;
        }
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        char *s = ms_text_trim(line);
        if (!*s)
            continue;
        char *key, *value;
        if (ms_text_key_value(s, &key, &value) != 0) {
            ms_text_errf(err, err_len, "%s:%d: expected 'key = value', got '%s'", name, lineno, s);
            return -1;
        }
        if (!strcmp(key, "format")) {
            if (strcmp(value, "multisteer-maxangles 1")) {
                ms_text_errf(err, err_len, "%s:%d: format = '%s' (allowed: 'multisteer-maxangles 1')", name,
                     lineno, value);
                return -1;
            }
            have_format = 1;
        } else if (!strcmp(key, "axles")) {
            uint64_t v = 0;
            if (ms_text_uint(value, 1, MS_MAX_AXLES, &v) != 0) {
                ms_text_errf(err, err_len, "%s:%d: axles = '%s' (allowed: integer 1..%d)", name, lineno, value,
                     MS_MAX_AXLES);
                return -1;
            }
            n_axles = (int)v;
        } else if ((key[0] == 'L' || key[0] == 'R') && key[1] >= '1' && key[1] <= '9' && !key[2]) {
            const int side = key[0] == 'R';
            const int ax = key[1] - '1';
            if (ax >= MS_MAX_AXLES) {
                ms_text_errf(err, err_len, "%s:%d: key '%s' (axles 1..%d)", name, lineno, key, MS_MAX_AXLES);
                return -1;
            }
            double deg = 0.0;
            int32_t mdeg = 0;
            const int pol = ms_text_number(value, &deg) != 0 ? -1 : ms_maxangle_deg_to_mdeg(deg, &mdeg);
            if (pol == -1) {
                ms_text_errf(err, err_len, "%s:%d: %s = '%s' (allowed: degrees in [-90, 90])", name, lineno, key,
                     value);
                return -1;
            }
            if (pol != 0) {
                ms_text_errf(err, err_len, "%s:%d: %s = '%s' (allowed: at most 3 decimals, 0.001 deg)", name,
                     lineno, key, value);
                return -1;
            }
            if (seen[side][ax]) {
                ms_text_errf(err, err_len, "%s:%d: %s given twice", name, lineno, key);
                return -1;
            }
            seen[side][ax] = 1;
            val[side][ax] = mdeg;
        } else if (!strncmp(key, "x_", 2)) {
            /* provenance, ignored */
        } else {
            ms_text_errf(err, err_len, "%s:%d: unknown key '%s' (allowed: format, axles, L1..L%d, R1..R%d, x_*)",
                 name, lineno, key, MS_MAX_AXLES, MS_MAX_AXLES);
            return -1;
        }
    }
    if (!have_format) {
        ms_text_errf(err, err_len, "%s: missing 'format = multisteer-maxangles 1'", name);
        return -1;
    }
    if (n_axles < 0) {
        ms_text_errf(err, err_len, "%s: missing 'axles = N'", name);
        return -1;
    }
    for (int side = 0; side < 2; side++)
        for (int a = 0; a < MS_MAX_AXLES; a++) {
            if (a < n_axles && !seen[side][a]) {
                ms_text_errf(err, err_len, "%s: missing %c%d (axles = %d needs L1..L%d and R1..R%d)", name,
                     side ? 'R' : 'L', a + 1, n_axles, n_axles, n_axles);
                return -1;
            }
            if (a >= n_axles && seen[side][a]) {
                ms_text_errf(err, err_len, "%s: %c%d given but axles = %d", name, side ? 'R' : 'L', a + 1, n_axles);
                return -1;
            }
        }
    out->n_axles = (uint8_t)n_axles;
    for (int a = 0; a < n_axles; a++) {
        out->thesis_mdeg[a] = val[0][a];
        out->thesis_mdeg[n_axles + a] = val[1][a];
    }
    return 0;
}

int ms_cfgfile_load(const char *path, ms_maxangles *out, char *err, size_t err_len)
{
    char *text = ms_read_text_file(path, err, err_len);
    if (!text)
        return -1;
    const int rc = ms_cfgfile_parse(text, path, out, err, err_len);
    free(text);
    return rc;
}

int ms_cfgfile_write(const char *path, const ms_maxangles *a, const char *extra_lines)
{
    ms_atomic_file af;
    FILE *f = ms_atomic_begin(&af, path, a->n_axles >= 1 && a->n_axles <= MS_MAX_AXLES);
    if (!f)
        return -1;
    fprintf(f, "# multisteer steering configuration: maximum wheel angles for a left turn,\n"
               "# thesis signs (front axles negative), degrees.  Read by steersim --config.\n"
               "format = multisteer-maxangles 1\naxles = %u\n",
            (unsigned)a->n_axles);
    if (extra_lines && *extra_lines)
        fprintf(f, "%s%s", extra_lines, extra_lines[strlen(extra_lines) - 1] == '\n' ? "" : "\n");
    for (int side = 0; side < 2; side++)
        for (int k = 0; k < a->n_axles; k++) {
            const int32_t m = a->thesis_mdeg[side * a->n_axles + k];
            const int32_t am = m < 0 ? -m : m;
            fprintf(f, "%c%d = %s%d.%03d\n", side ? 'R' : 'L', k + 1, m < 0 ? "-" : "", (int)(am / 1000),
                    (int)(am % 1000));
        }
    return ms_atomic_commit(&af);
}

void ms_maxangles_to_deg(const ms_maxangles *a, double *deg)
{
    for (int i = 0; i < 2 * a->n_axles; i++)
        deg[i] = a->thesis_mdeg[i] / 1000.0;
}
