/* ms_tirfile.c - PAC2002 .tir parser, see ms_tirfile.h. */
#include "ms_tirfile.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef struct {
    const char *key;
    size_t off;
} tir_key;

#define K(name, field) { name, offsetof(ms_tire_params, field) }
/* Every coefficient the model uses (ms_tire.h); all are required. */
static const tir_key tir_keys[] = {
    K("FNOMIN", fnomin_n), K("UNLOADED_RADIUS", unloaded_radius_m), K("WIDTH", width_m),
    K("VERTICAL_STIFFNESS", vertical_stiffness_n_per_m),
    K("LFZO", lfzo), K("LCX", lcx), K("LMUX", lmux), K("LEX", lex), K("LKX", lkx), K("LHX", lhx),
    K("LVX", lvx), K("LCY", lcy), K("LMUY", lmuy), K("LEY", ley), K("LKY", lky), K("LHY", lhy),
    K("LVY", lvy), K("LXAL", lxal), K("LYKA", lyka), K("LVYKA", lvyka), K("LSGAL", lsgal),
    K("PCX1", pcx1), K("PDX1", pdx1), K("PDX2", pdx2), K("PEX1", pex1), K("PEX2", pex2),
    K("PEX3", pex3), K("PEX4", pex4), K("PKX1", pkx1), K("PKX2", pkx2), K("PKX3", pkx3),
    K("PHX1", phx1), K("PHX2", phx2), K("PVX1", pvx1), K("PVX2", pvx2),
    K("RBX1", rbx1), K("RBX2", rbx2), K("RCX1", rcx1), K("REX1", rex1), K("REX2", rex2), K("RHX1", rhx1),
    K("PCY1", pcy1), K("PDY1", pdy1), K("PDY2", pdy2), K("PEY1", pey1), K("PEY2", pey2),
    K("PEY3", pey3), K("PKY1", pky1), K("PKY2", pky2), K("PHY1", phy1), K("PHY2", phy2),
    K("PVY1", pvy1), K("PVY2", pvy2),
    K("RBY1", rby1), K("RBY2", rby2), K("RBY3", rby3), K("RCY1", rcy1), K("REY1", rey1),
    K("REY2", rey2), K("RHY1", rhy1), K("RHY2", rhy2), K("RVY1", rvy1), K("RVY2", rvy2),
    K("RVY4", rvy4), K("RVY5", rvy5), K("RVY6", rvy6),
    K("PTY1", pty1), K("PTY2", pty2), K("QSY1", qsy1),
};
#undef K
#define N_TIR_KEYS (sizeof tir_keys / sizeof tir_keys[0])

static ms_real *field_of(ms_tire_params *tp, size_t i) { return (ms_real *)(void *)((char *)tp + tir_keys[i].off); }

size_t ms_tire_param_count(void) { return N_TIR_KEYS; }

const char *ms_tire_param_name(size_t i) { return i < N_TIR_KEYS ? tir_keys[i].key : NULL; }

static int find_key(const char *key)
{
    for (size_t i = 0; i < N_TIR_KEYS; i++)
        if (!strcasecmp(tir_keys[i].key, key))
            return (int)i;
    return -1;
}

int ms_tire_param_set(ms_tire_params *tp, const char *key, double value)
{
    int i = find_key(key);
    if (i < 0)
        return -1;
    *field_of(tp, (size_t)i) = (ms_real)value;
    return 0;
}

int ms_tire_param_get(const ms_tire_params *tp, const char *key, double *value)
{
    int i = find_key(key);
    if (i < 0)
        return -1;
    *value = (double)*(const ms_real *)(const void *)((const char *)tp + tir_keys[i].off);
    return 0;
}

/* The range a .tir file allows for a used key (ms_tire_check then checks the
 * model's own conditions): the dimensions and the nominal load physically, the
 * scaling factors (L...) 0 .. 100, every Magic Formula coefficient |x| <= 1000
 * (published sets stay below 100; a larger value is a typing error that would
 * overflow the formula's exponentials). */
static void tir_range(const char *key, double *lo, double *hi)
{
    static const struct {
        const char *key;
        double lo, hi;
    } dims[] = {
        {"FNOMIN", 100.0, 1e6}, {"UNLOADED_RADIUS", 0.05, 3.0}, {"WIDTH", 0.01, 2.0},
        {"VERTICAL_STIFFNESS", 1e3, 1e9},
    };
    for (size_t i = 0; i < sizeof dims / sizeof dims[0]; i++)
        if (!strcasecmp(key, dims[i].key)) {
            *lo = dims[i].lo;
            *hi = dims[i].hi;
            return;
        }
    const int scaling = key[0] == 'L' || key[0] == 'l';
    *lo = scaling ? 0.0 : -1e3;
    *hi = scaling ? 100.0 : 1e3;
}

/* Strip a quoted string value: 'tir' -> tir. */
static char *unquote(char *v)
{
    size_t n = strlen(v);
    if (n >= 2 && (v[0] == '\'' || v[0] == '"') && v[n - 1] == v[0]) {
        v[n - 1] = '\0';
        return v + 1;
    }
    return v;
}

int ms_tirfile_parse(const char *text, const char *name, ms_tire_params *tp, char *err, size_t errlen)
{
    unsigned char seen[N_TIR_KEYS];
    memset(seen, 0, sizeof seen);
    /* Every field has a required key (checked below), so start from zeros
     * rather than *tp: callers may pass an uninitialised struct (output only). */
    ms_tire_params t;
    memset(&t, 0, sizeof t);
    char line[1024], section[1024] = "";
    unsigned lineno = 0;
    const char *p = text;
    int got, rc = -1;
    /* every key at most once per section (the used ones at most once in the file) */
    ms_text_keys keys;
    ms_text_keys_init(&keys, true);
    while ((got = ms_text_next_line(&p, line, sizeof line)) != 0) {
        lineno++;
        if (got < 0) {
            snprintf(err, errlen, "%s:%u: line longer than %zu characters", name, lineno, sizeof line - 1);
            goto out;
        }
        /* '$' starts a comment, except inside a quoted string value */
        char *c = line;
        int inq = 0;
        for (; *c; c++) {
            if (*c == '\'')
                inq = !inq;
            else if (*c == '$' && !inq) {
                *c = '\0';
                break;
            }
        }
        char *s = ms_text_trim(line);
        if (s[0] == '[') {
            snprintf(section, sizeof section, "%s", s);   /* fits: same buffer size */
            continue;
        }
        if (!*s || s[0] == '!' || s[0] == '{' || s[0] == '#')
            continue;   /* blank, comment or table-block marker */
        char *key, *val;
        if (ms_text_key_value(s, &key, &val) != 0)
            continue;   /* free text (e.g. the [SHAPE] table rows) is not used */
        unsigned first = 0;
        const int dup = ms_text_keys_add(&keys, section, key, lineno, &first);
        if (dup < 0) {
            snprintf(err, errlen, "%s:%u: out of memory", name, lineno);
            goto out;
        }
        if (dup > 0) {
            snprintf(err, errlen, "%s:%u: %s given twice in %s (first on line %u)", name, lineno, key,
                     section[0] ? section : "the file", first);
            goto out;
        }
        val = unquote(val);
        if (!strcasecmp(key, "FILE_TYPE") && strcasecmp(val, "tir") && strcasecmp(val, "tyr")) {
            snprintf(err, errlen, "%s:%u: FILE_TYPE = '%s', expected 'tir'", name, lineno, val);
            goto out;
        }
        if (!strcasecmp(key, "PROPERTY_FILE_FORMAT") || !strcasecmp(key, "FITTYP")) {
            /* PAC2002 is FITTYP 6 (MF-Tyre 5.x compatible set) */
            if (strcasecmp(val, "PAC2002") && strcasecmp(val, "MF_05") && strcasecmp(val, "6") &&
                strcasecmp(val, "5") && strcasecmp(val, "PAC2002_MF52")) {
                snprintf(err, errlen, "%s:%u: %s = '%s', this parser reads PAC2002 only", name, lineno, key, val);
                goto out;
            }
            continue;
        }
        int i = find_key(key);
        if (i < 0)
            continue;   /* keys the model does not use */
        double v;
        if (ms_text_number(val, &v) != 0) {
            snprintf(err, errlen, "%s:%u: %s = '%s' is not a number (allowed: a decimal number)", name, lineno,
                     tir_keys[i].key, val);
            goto out;
        }
        double lo, hi;
        tir_range(tir_keys[i].key, &lo, &hi);
        if (!(v >= lo && v <= hi)) {
            snprintf(err, errlen, "%s:%u: %s = %s is out of range (allowed: %g .. %g)", name, lineno,
                     tir_keys[i].key, val, lo, hi);
            goto out;
        }
        if (seen[i]) {
            snprintf(err, errlen, "%s:%u: %s given twice", name, lineno, tir_keys[i].key);
            goto out;
        }
        seen[i] = 1;
        *field_of(&t, (size_t)i) = (ms_real)v;
    }
    for (size_t i = 0; i < N_TIR_KEYS; i++) {
        if (!seen[i]) {
            snprintf(err, errlen, "%s: missing key %s (needed by the PAC2002 model)", name, tir_keys[i].key);
            goto out;
        }
    }
    const char *bad = NULL;
    ms_tire_error te = ms_tire_check(&t, &bad);
    if (te != MS_TIRE_OK) {
        double v = 0.0;
        ms_tire_param_get(&t, bad, &v);
        snprintf(err, errlen, "%s: %s = %g is out of range%s", name, bad, v,
                 te == MS_TIRE_E_SIGN ? " (PKY1 must be < 0: TNO/ISO sign convention)" : "");
        goto out;
    }
    *tp = t;
    rc = 0;
out:
    ms_text_keys_free(&keys);
    return rc;
}

int ms_tirfile_load(const char *path, ms_tire_params *tp, char *err, size_t errlen)
{
    char *text = ms_read_text_file(path, err, errlen);
    if (!text)
        return -1;
    char vis[512];
    int rc = ms_tirfile_parse(text, ms_text_visible(path, vis, sizeof vis), tp, err, errlen);
    free(text);
    return rc;
}
