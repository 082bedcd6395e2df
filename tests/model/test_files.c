/* test_files.c - vehicle-file and .tir parsers; the shipped files are the built-in vehicle. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ms_test.h"
#include "ms_tirfile.h"
#include "ms_vehfile.h"

/* Every key of the vehicle and the tire compared exactly. */
static int same_vehicle(const ms_vehicle_params *a, const ms_vehicle_params *b, char *why, size_t n)
{
    if (a->n_axles != b->n_axles) {
        snprintf(why, n, "n_axles %u vs %u", a->n_axles, b->n_axles);
        return 0;
    }
    char key[64];
    for (size_t i = 0; i < ms_vehicle_param_count(a->n_axles); i++) {
        double x, y;
        if (ms_vehicle_param_name(a->n_axles, i, key, sizeof key) || ms_vehicle_param_get(a, key, &x) ||
            ms_vehicle_param_get(b, key, &y)) {
            snprintf(why, n, "key %zu not readable", i);
            return 0;
        }
        if (x != y) {
            snprintf(why, n, "%s: %.17g vs %.17g", key, x, y);
            return 0;
        }
    }
    for (size_t i = 0; i < ms_tire_param_count(); i++) {
        double x, y;
        const char *k = ms_tire_param_name(i);
        if (ms_tire_param_get(&a->tire, k, &x) || ms_tire_param_get(&b->tire, k, &y)) {
            snprintf(why, n, "tire key %s not readable", k);
            return 0;
        }
        if (x != y) {
            snprintf(why, n, "tire %s: %.17g vs %.17g", k, x, y);
            return 0;
        }
    }
    return 1;
}

/* data/ref8x8.veh + data/ref8x8.tir are exactly the embedded default vehicle. */
static void test_shipped_files_are_default(void)
{
    ms_vehicle_params p;
    memset(&p, 0, sizeof p);
    char err[512], why[256];
    int rc = ms_vehfile_load("data/ref8x8.veh", &p, err, sizeof err);
    MS_CHECK_MSG(rc == 0, "%s", err);
    if (rc == 0)
        MS_CHECK_MSG(same_vehicle(&p, &ms_vehicle_ref8x8, why, sizeof why), "differs: %s", why);
    /* and every numeric field of the struct is reachable by a key (none forgotten by the tables) */
    ms_vehicle_params z;
    memset(&z, 0, sizeof z);
    char key[64];
    for (size_t i = 0; i < ms_vehicle_param_count(4); i++) {
        MS_CHECK(ms_vehicle_param_name(4, i, key, sizeof key) == 0);
        double v = 0;
        MS_CHECK(ms_vehicle_param_get(&ms_vehicle_ref8x8, key, &v) == 0);
        MS_CHECK(ms_vehicle_param_set(&z, key, v) == 0);
    }
    for (size_t i = 0; i < ms_tire_param_count(); i++) {
        double v = 0;
        MS_CHECK(ms_tire_param_get(&ms_vehicle_ref8x8.tire, ms_tire_param_name(i), &v) == 0);
        MS_CHECK(ms_tire_param_set(&z.tire, ms_tire_param_name(i), v) == 0);
    }
    MS_CHECK_MSG(memcmp(&z, &ms_vehicle_ref8x8, sizeof z) == 0,
                 "copying every key does not reproduce the struct: a field has no key");
}

static char *slurp(const char *path)
{
    char err[256];
    return ms_read_text_file(path, err, sizeof err);
}

/* Replace the first line starting with `key` (after spaces) by `repl` (NULL: delete it). */
static char *edit(const char *text, const char *key, const char *repl)
{
    size_t n = strlen(text);
    char *out = malloc(n + (repl ? strlen(repl) : 0) + 2);
    const char *p = text;
    char *o = out;
    int done = 0;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p + 1) : strlen(p);
        const char *s = p;
        while (*s == ' ')
            s++;
        size_t kl = strlen(key);
        if (!done && !strncmp(s, key, kl) && (s[kl] == ' ' || s[kl] == '=')) {
            done = 1;
            if (repl) {
                strcpy(o, repl);
                o += strlen(repl);
                *o++ = '\n';
            }
        } else {
            memcpy(o, p, len);
            o += len;
        }
        p += len;
    }
    *o = '\0';
    return out;
}

/* A .tir with a missing or non-numeric key is rejected naming the key. */
static void test_tir_errors(void)
{
    char *t = slurp("data/ref8x8.tir");
    MS_CHECK(t != NULL);
    if (!t)
        return;
    ms_tire_params tp;
    char err[512];
    MS_CHECK(ms_tirfile_parse(t, "ref", &tp, err, sizeof err) == 0);
    const char *keys[] = { "PKY1", "FNOMIN", "LKY", "RBY1", "QSY1", "PTY2" };
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        char *m = edit(t, keys[i], NULL);
        MS_CHECK(ms_tirfile_parse(m, "t.tir", &tp, err, sizeof err) == -1);
        MS_CHECK_MSG(strstr(err, "missing") && strstr(err, keys[i]), "missing %s: '%s'", keys[i], err);
        free(m);
        char repl[64];
        snprintf(repl, sizeof repl, "%s = abc $comment", keys[i]);
        m = edit(t, keys[i], repl);
        MS_CHECK(ms_tirfile_parse(m, "t.tir", &tp, err, sizeof err) == -1);
        MS_CHECK_MSG(strstr(err, "not a number") && strstr(err, keys[i]), "non-numeric %s: '%s'", keys[i], err);
        free(m);
    }
    char *m = edit(t, "PKY1", "PKY1 = 10.289");
    MS_CHECK(ms_tirfile_parse(m, "t.tir", &tp, err, sizeof err) == -1);
    MS_CHECK(strstr(err, "PKY1") != NULL);
    free(m);
    m = edit(t, "PROPERTY_FILE_FORMAT", "PROPERTY_FILE_FORMAT = 'MF62'");
    MS_CHECK(ms_tirfile_parse(m, "t.tir", &tp, err, sizeof err) == -1);
    free(m);
    /* case-insensitive keys and trailing comments, as tools write them */
    m = edit(t, "PCY1", "pcy1 = 1.5 $ shape");
    MS_CHECK(ms_tirfile_parse(m, "t.tir", &tp, err, sizeof err) == 0);
    MS_CHECK(tp.pcy1 == (ms_real)1.5);
    free(m);
    MS_CHECK(ms_tirfile_load("data/does-not-exist.tir", &tp, err, sizeof err) == -1);
    free(t);
}

/* The file-input policy in .tir files: NaN, inf and hex are not numbers (named
 * at parse time, not as "state not finite" later), a used key outside its range
 * is refused with the range, and any key given twice in a section is refused. */
static void test_tir_policy(void)
{
    char *t = slurp("data/ref8x8.tir");
    MS_CHECK(t != NULL);
    if (!t)
        return;
    ms_tire_params tp;
    char err[512];
    struct {
        const char *key, *repl, *expect;
    } cases[] = {
        { "LKY", "LKY = nan", "LKY = 'nan' is not a number" },
        { "PDY1", "PDY1 = inf", "PDY1 = 'inf' is not a number" },
        { "PEY1", "PEY1 = -inf $ x", "PEY1 = '-inf' is not a number" },
        { "PKX1", "PKX1 = 0x10", "PKX1 = '0x10' is not a number" },
        { "PDY1", "PDY1 = 5000", "PDY1 = 5000 is out of range (allowed: -1000 .. 1000)" },
        { "LKY", "LKY = -1", "LKY = -1 is out of range (allowed: 0 .. 100)" },
        { "FNOMIN", "FNOMIN = 1e300", "FNOMIN = 1e300 is out of range (allowed: 100 .. 1e+06)" },
        { "FILE_TYPE", "FILE_TYPE = 'tir'\nFILE_TYPE = 'tir'", ":3: FILE_TYPE given twice in [MDI_HEADER] (first on line 2)" },
        { "TYRESIDE", "TYRESIDE = 'LEFT'\ntyreside = 'RIGHT'", "tyreside given twice in [MODEL]" },
        { "LKY", "LKY = 0.9203\nlky = 0.9203", "lky given twice" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *m = edit(t, cases[i].key, cases[i].repl);
        MS_CHECK_MSG(ms_tirfile_parse(m, "t.tir", &tp, err, sizeof err) == -1, "case %zu accepted", i);
        MS_CHECK_MSG(strstr(err, cases[i].expect) != NULL, "case %zu: '%s' lacks '%s'", i, err, cases[i].expect);
        free(m);
    }
    /* the same unused key in two sections is two keys */
    char *m = edit(t, "TYRESIDE", "TYRESIDE = 'LEFT'\n[OTHER]\nTYRESIDE = 'LEFT'\n[MODEL2]");
    MS_CHECK_MSG(ms_tirfile_parse(m, "t.tir", &tp, err, sizeof err) == 0, "%s", err);
    free(m);
    free(t);
}

/* Vehicle files: missing, unknown, duplicate, non-numeric keys and out-of-range values are named. */
static void test_veh_errors(void)
{
    char *t = slurp("data/ref8x8.veh");
    MS_CHECK(t != NULL);
    if (!t)
        return;
    ms_vehicle_params p = ms_vehicle_ref8x8;
    char err[512];
    MS_CHECK(ms_vehfile_parse(t, "v", "data", &p, err, sizeof err) == 0);
    struct {
        const char *key, *repl, *expect;
    } cases[] = {
        { "mass_kg", NULL, "missing key mass_kg" },
        { "mass_kg", "mass_kg = heavy", "not a number" },
        { "mass_kg", "mass_kg = -5", "mass_kg" },
        { "mass_kg", "mas_kg = 24500", "unknown key 'mas_kg'" },
        { "cog_height_m", "cog_height_m = 1.35\ncog_height_m = 1.4", "given twice" },
        { "n_axles", "n_axles = 7", "n_axles" },
        { "n_axles", "n_axles = 3", "[axle4] but n_axles = 3" },
        { "track_m", NULL, "missing key track_m in [axle1]" },
        { "x_m", "x_m = -3.0", "axle1.x_m" },
        { "file", "file = nothere.tir", "nothere.tir" },
        { "file", "name = x.tir", "unknown key 'name' in [tire]" },
        /* the file-input policy: one number grammar, physical ranges, no duplicates */
        { "mass_kg", "mass_kg = 0x5fb4", "mass_kg = '0x5fb4' is not a number" },
        { "mass_kg", "mass_kg = nan", "mass_kg = 'nan' is not a number" },
        { "mass_kg", "mass_kg = 1e999", "mass_kg = '1e999' is not a number" },
        { "body_width_m", "body_width_m = 1e-300", "body_width_m = 1e-300 is out of range (allowed: 0.3 .. 6)" },
        { "body_front_m", "body_front_m = 1e300", "body_front_m = 1e300 is out of range (allowed: 0.1 .. 30)" },
        { "track_m", "track_m = 230", "axle1.track_m = 230 is out of range (allowed: 0.3 .. 5)" },
        /* issue 12's keys: the plausible ranges of docs/model.md */
        { "kingpin_inclination_deg", "kingpin_inclination_deg = 12",
          "axle1.kingpin_inclination_deg = 12 is out of range (allowed: 0 .. 10)" },
        { "caster_deg", "caster_deg = -1", "axle1.caster_deg = -1 is out of range (allowed: 0 .. 6)" },
        { "scrub_radius_m", "scrub_radius_m = 40.2", "axle1.scrub_radius_m = 40.2 is out of range (allowed: 0 .. 0.1)" },
        { "caster_trail_m", "caster_trail_m = 0.07", "axle1.caster_trail_m = 0.07 is out of range (allowed: 0 .. 0.065)" },
        { "compliance_steer_deg_per_knm", "compliance_steer_deg_per_knm = 1.6",
          "axle1.compliance_steer_deg_per_knm = 1.6 is out of range (allowed: 0 .. 1.5)" },
        { "compliance_steer_deg_per_kn", "compliance_steer_deg_per_kn = -0.01",
          "axle1.compliance_steer_deg_per_kn = -0.01 is out of range (allowed: 0 .. 0.15)" },
        { "file", "file = ref8x8.tir\nfile = ref8x8.tir", "[tire] file given twice" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *m = edit(t, cases[i].key, cases[i].repl);
        ms_vehicle_params q = ms_vehicle_ref8x8;
        MS_CHECK_MSG(ms_vehfile_parse(m, "v", "data", &q, err, sizeof err) == -1, "case %zu accepted", i);
        MS_CHECK_MSG(strstr(err, cases[i].expect) != NULL, "case %zu: '%s' lacks '%s'", i, err, cases[i].expect);
        MS_CHECK(memcmp(&q, &ms_vehicle_ref8x8, sizeof q) == 0);   /* unchanged on error */
        free(m);
    }
    free(t);
}

/* The optional [layout] section (steeropt axles' bounds): keys read, absent ones flagged, each
 * range-checked, no repeats or unknown keys; the plain reader accepts it and the vehicle is the
 * same. */
static void test_veh_layout_section(void)
{
    char *t = slurp("data/ref8x8.veh");
    MS_CHECK(t != NULL);
    if (!t)
        return;
    char err[512];
    const size_t n = strlen(t) + 256;
    char *m = malloc(n);
    MS_CHECK(m != NULL);
    if (!m) {
        free(t);
        return;
    }
    snprintf(m, n, "%s\n[layout]\nwheel_gap_m = 0.3\noverhang_rear_m = 0.25\n", t);
    ms_vehicle_params p = ms_vehicle_ref8x8, q = ms_vehicle_ref8x8;
    ms_veh_layout lay;
    MS_CHECK(ms_vehfile_parse_layout(m, "v", "data", &p, &lay, err, sizeof err) == 0);
    MS_CHECK(!lay.has[0] && lay.has[1] && lay.has[2] && lay.value[1] == 0.25 && lay.value[2] == 0.3);
    MS_CHECK(ms_vehfile_parse(m, "v", "data", &q, err, sizeof err) == 0);
    MS_CHECK(memcmp(&p, &q, sizeof p) == 0);
    MS_CHECK(ms_vehfile_parse_layout(t, "v", "data", &p, &lay, err, sizeof err) == 0);
    MS_CHECK(!lay.has[0] && !lay.has[1] && !lay.has[2]);
    const struct { const char *text, *expect; } bad[] = {
        {"[layout]\nwheel_gap_m = 11\n", "layout.wheel_gap_m = 11 is out of range (allowed: 0 .. 10)"},
        {"[layout]\noverhang_front_m = -0.1\n", "layout.overhang_front_m = -0.1 is out of range"},
        {"[layout]\nwheel_gap_m = 0.2\nwheel_gap_m = 0.3\n", "layout.wheel_gap_m given twice"},
        {"[layout]\nwheelgap_m = 0.2\n", "unknown key 'wheelgap_m' in [layout] (allowed: overhang_front_m"},
        {"[layout]\n[layout]\n", "section [layout] given twice"},
        {"[layout]\nwheel_gap_m = wide\n", "wheel_gap_m = 'wide' is not a number"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(m, n, "%s\n%s", t, bad[i].text);
        MS_CHECK_MSG(ms_vehfile_parse_layout(m, "v", "data", &p, &lay, err, sizeof err) == -1, "case %zu accepted", i);
        MS_CHECK_MSG(strstr(err, bad[i].expect) != NULL, "case %zu: '%s' lacks '%s'", i, err, bad[i].expect);
    }
    free(m);
    free(t);
}

/* Every vehicle key but n_axles has a physical range, and the reference
 * vehicle sits inside every one. */
static void test_veh_ranges(void)
{
    char key[64];
    for (size_t i = 0; i < ms_vehicle_param_count(MS_MAX_AXLES); i++) {
        MS_CHECK(ms_vehicle_param_name(MS_MAX_AXLES, i, key, sizeof key) == 0);
        if (!strcmp(key, "n_axles"))
            continue;
        double lo = 0, hi = 0, v = 0;
        MS_CHECK_MSG(ms_vehfile_range(key, &lo, &hi) == 0, "%s has no range", key);
        if (i < ms_vehicle_param_count(ms_vehicle_ref8x8.n_axles) &&
            ms_vehicle_param_get(&ms_vehicle_ref8x8, key, &v) == 0)
            MS_CHECK_MSG(v >= lo && v <= hi, "reference %s = %g outside %g .. %g", key, v, lo, hi);
    }
    double lo, hi;
    MS_CHECK(ms_vehfile_range("no_such_key", &lo, &hi) == -1);
}

/* A written vehicle file reads back to the same vehicle; param_set names keys. */
static void test_write_roundtrip(void)
{
    ms_vehicle_params p = ms_vehicle_ref8x8;
    MS_CHECK(ms_vehicle_param_set(&p, "axle2.x_m", 1.1) == 0);
    MS_CHECK(ms_vehicle_param_set(&p, "tire.LKY", 0.9) == 0);
    MS_CHECK(ms_vehicle_param_set(&p, "roll_stiffness_nm_per_rad", 7.0e5) == 0);
    MS_CHECK(ms_vehicle_param_set(&p, "no_such_key", 1) == -1);
    MS_CHECK(ms_vehicle_param_set(&p, "axle9.x_m", 1) == -1);
    MS_CHECK(ms_vehicle_param_set(&p, "tire.NOPE", 1) == -1);
    MS_CHECK(p.axle[1].x_m == (ms_real)1.1 && p.tire.lky == (ms_real)0.9);
    char path[128], err[512];
    snprintf(path, sizeof path, "build/test_vehfile_%ld.veh", (long)getpid());
    MS_CHECK(ms_vehfile_write(path, &p, NULL, err, sizeof err) == 0);
    ms_vehicle_params q = ms_vehicle_ref8x8;   /* tire comes from here (no [tire] section written) */
    q.tire.lky = (ms_real)0.9;
    MS_CHECK_MSG(ms_vehfile_load(path, &q, err, sizeof err) == 0, "%s", err);
    char why[256];
    MS_CHECK_MSG(same_vehicle(&p, &q, why, sizeof why), "round trip differs: %s", why);
    remove(path);
}

int main(void)
{
    MS_RUN(test_shipped_files_are_default);
    MS_RUN(test_tir_errors);
    MS_RUN(test_tir_policy);
    MS_RUN(test_veh_errors);
    MS_RUN(test_veh_layout_section);
    MS_RUN(test_veh_ranges);
    MS_RUN(test_write_roundtrip);
    return ms_test_finish();
}
