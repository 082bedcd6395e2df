/* ms_vehfile.c - vehicle parameter files, see ms_vehfile.h. */
#include "ms_vehfile.h"

#include "ms_atomic_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "ms_tirfile.h"

typedef struct {
    const char *key;
    size_t off;
} veh_key;

#define V(field) { #field, offsetof(ms_vehicle_params, field) }
static const veh_key veh_keys[] = {
    V(mass_kg), V(cog_height_m), V(yaw_inertia_kgm2), V(roll_inertia_kgm2),
    V(roll_stiffness_nm_per_rad), V(roll_damping_nms_per_rad), V(wheel_inertia_kgm2),
    V(drive_torque_max_nm), V(brake_torque_max_nm), V(drag_area_m2), V(air_density_kg_per_m3),
    V(body_front_m), V(body_rear_m), V(body_width_m), V(overall_width_m), V(speed_kp_per_mps), V(speed_ki_per_m),
};
#undef V
#define A(field) { #field, offsetof(ms_axle_params, field) }
static const veh_key axle_keys[] = {
    A(x_m), A(track_m), A(unsprung_mass_kg), A(spring_rate_n_per_m), A(roll_stiffness_share),
    A(roll_centre_height_m), A(bump_travel_m), A(rebound_travel_m), A(bump_stop_rate_n_per_m),
    A(rebound_stop_rate_n_per_m), A(drive_share),
    /* wheel-angle geometry and compliance steer */
    A(kingpin_inclination_deg), A(caster_deg), A(scrub_radius_m), A(caster_trail_m),
    A(compliance_steer_deg_per_knm), A(compliance_steer_deg_per_kn),
};
#undef A
/* The physical range of every key a vehicle file gives (ms_vehicle_check then
 * checks the combination).  Wide enough for any road or off-road vehicle from
 * a car to a heavy truck; a value outside is a typing or unit error, refused
 * with the range in the message.  Keys without an entry here fail
 * test_veh_ranges (tests/model/test_files.c). */
typedef struct {
    const char *key;
    double lo, hi;
} veh_range;

static const veh_range veh_ranges[] = {
    {"mass_kg", 100.0, 1e6}, {"cog_height_m", 0.05, 5.0}, {"yaw_inertia_kgm2", 10.0, 1e8},
    {"roll_inertia_kgm2", 1.0, 1e7}, {"roll_stiffness_nm_per_rad", 1e3, 1e9},
    {"roll_damping_nms_per_rad", 0.0, 1e8}, {"wheel_inertia_kgm2", 0.01, 1e3},
    {"drive_torque_max_nm", 0.0, 1e6}, {"brake_torque_max_nm", 0.0, 1e6}, {"drag_area_m2", 0.0, 100.0},
    {"air_density_kg_per_m3", 0.0, 2.0}, {"body_front_m", 0.1, 30.0}, {"body_rear_m", 0.1, 30.0},
    {"body_width_m", 0.3, 6.0}, {"overall_width_m", 0.3, 6.0}, {"speed_kp_per_mps", 0.0, 100.0},
    {"speed_ki_per_m", 0.0, 100.0},
    /* [axleN] */
    {"x_m", -20.0, 20.0}, {"track_m", 0.3, 5.0}, {"unsprung_mass_kg", 0.0, 1e5},
    {"spring_rate_n_per_m", 1e3, 1e8}, {"roll_stiffness_share", 0.0, 1.0}, {"roll_centre_height_m", 0.0, 5.0},
    {"bump_travel_m", 0.001, 1.0}, {"rebound_travel_m", 0.001, 1.0}, {"bump_stop_rate_n_per_m", 1e3, 1e10},
    {"rebound_stop_rate_n_per_m", 1e3, 1e10}, {"drive_share", 0.0, 1.0},
    /* [axleN] wheel-angle geometry and compliance steer: the plausible ranges sourced in
     * docs/model.md (heavy-truck kingpin geometry and compliance; the calibration's
     * bounds), with 0 allowed for each (a vertical kingpin through the contact centre and
     * rigid wheels: the model without geometry or compliance) */
    {"kingpin_inclination_deg", 0.0, 10.0}, {"caster_deg", 0.0, 6.0}, {"scrub_radius_m", 0.0, 0.10},
    {"caster_trail_m", 0.0, 0.065}, {"compliance_steer_deg_per_knm", 0.0, 1.5},
    {"compliance_steer_deg_per_kn", 0.0, 0.15},
    /* [layout]: the bounds of an axle-position study (steeropt axles), optional */
    {"overhang_front_m", 0.0, 10.0}, {"overhang_rear_m", 0.0, 10.0}, {"wheel_gap_m", 0.0, 10.0},
};

/* The [layout] keys, in the order of ms_veh_layout's has[] and value[]. */
static const char *const layout_keys[MS_VEH_LAYOUT_KEYS] = {"overhang_front_m", "overhang_rear_m", "wheel_gap_m"};

static const veh_range *range_of(const char *key)
{
    for (size_t i = 0; i < sizeof veh_ranges / sizeof veh_ranges[0]; i++)
        if (!strcmp(veh_ranges[i].key, key))
            return &veh_ranges[i];
    return NULL;
}

int ms_vehfile_range(const char *key, double *lo, double *hi)
{
    const char *k = key;
    if (!strncmp(k, "axle", 4) && k[4] >= '1' && k[4] <= '9' && k[5] == '.')
        k += 6;
    const veh_range *r = range_of(k);
    if (!r)
        return -1;
    *lo = r->lo;
    *hi = r->hi;
    return 0;
}

#define N_VEH (sizeof veh_keys / sizeof veh_keys[0])
#define N_AXK (sizeof axle_keys / sizeof axle_keys[0])

static int find(const veh_key *t, size_t n, const char *key)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(t[i].key, key))
            return (int)i;
    return -1;
}

/* Resolve a "key", "axleN.key" or "tire.KEY" name to the scalar it names. */
static ms_real *resolve(ms_vehicle_params *p, const char *key)
{
    int i = find(veh_keys, N_VEH, key);
    if (i >= 0)
        return (ms_real *)(void *)((char *)p + veh_keys[i].off);
    if (!strncmp(key, "axle", 4) && key[4] >= '1' && key[4] <= '0' + MS_MAX_AXLES && key[5] == '.') {
        int j = find(axle_keys, N_AXK, key + 6);
        if (j < 0)
            return NULL;
        return (ms_real *)(void *)((char *)&p->axle[key[4] - '1'] + axle_keys[j].off);
    }
    return NULL;
}

int ms_vehicle_param_set(ms_vehicle_params *p, const char *key, double value)
{
    if (!strcmp(key, "n_axles")) {
        if (!(value >= 1.0 && value <= (double)MS_MAX_AXLES) || value != (double)(int)value)
            return -1;
        p->n_axles = (uint8_t)value;
        return 0;
    }
    if (!strncmp(key, "tire.", 5))
        return ms_tire_param_set(&p->tire, key + 5, value);
    ms_real *f = resolve(p, key);
    if (!f)
        return -1;
    *f = (ms_real)value;
    return 0;
}

int ms_vehicle_param_get(const ms_vehicle_params *p, const char *key, double *value)
{
    if (!strcmp(key, "n_axles")) {
        *value = p->n_axles;
        return 0;
    }
    if (!strncmp(key, "tire.", 5))
        return ms_tire_param_get(&p->tire, key + 5, value);
    ms_vehicle_params tmp = *p;
    ms_real *f = resolve(&tmp, key);
    if (!f)
        return -1;
    *value = (double)*f;
    return 0;
}

size_t ms_vehicle_param_count(uint8_t n_axles)
{
    unsigned n = n_axles <= MS_MAX_AXLES ? n_axles : MS_MAX_AXLES;
    return 1 + N_VEH + n * N_AXK;
}

int ms_vehicle_param_name(uint8_t n_axles, size_t i, char *buf, size_t len)
{
    if (i == 0)
        return snprintf(buf, len, "n_axles") < (int)len ? 0 : -1;
    i--;
    if (i < N_VEH)
        return snprintf(buf, len, "%s", veh_keys[i].key) < (int)len ? 0 : -1;
    i -= N_VEH;
    if (i / N_AXK >= n_axles)
        return -1;
    return snprintf(buf, len, "axle%u.%s", (unsigned)(i / N_AXK + 1), axle_keys[i % N_AXK].key) < (int)len ? 0 : -1;
}

/* 1 after "name:line: KEY = VAL is out of range (allowed: LO .. HI)" when d is outside key's range. */
static int out_of_range(const char *name, unsigned lineno, const char *where, const char *key, const char *val,
                        double d, char *err, size_t errlen)
{
    const veh_range *rg = range_of(key);
    if (!rg || (d >= rg->lo && d <= rg->hi))
        return 0;
    snprintf(err, errlen, "%s:%u: %s%s = %s is out of range (allowed: %g .. %g)", name, lineno, where, key, val,
             rg->lo, rg->hi);
    return 1;
}

static int parse_any(const char *text, const char *name, const char *base_dir, ms_vehicle_params *p,
                     ms_veh_layout *lay_out, char *err, size_t errlen)
{
    ms_vehicle_params v = *p;
    ms_veh_layout lay;
    memset(&lay, 0, sizeof lay);
    unsigned char seen_veh[N_VEH + 1];
    unsigned char seen_ax[MS_MAX_AXLES][N_AXK];
    unsigned char seen_sec[MS_MAX_AXLES + 3];
    memset(seen_veh, 0, sizeof seen_veh);
    memset(seen_ax, 0, sizeof seen_ax);
    memset(seen_sec, 0, sizeof seen_sec);
    int sec = -1;           /* -1 none, 0 vehicle, 1..6 axleN, 7 tire, 8 layout */
    int n_axles = -1;
    char tire_file[1024] = "";
    unsigned lineno = 0;
    char line[1024];
    const char *q = text;
    int got;
    while ((got = ms_text_next_line(&q, line, sizeof line)) != 0) {
        lineno++;
        if (got < 0) {
            snprintf(err, errlen, "%s:%u: line longer than %zu characters", name, lineno, sizeof line - 1);
            return -1;
        }
        char *c = strpbrk(line, "#;");
        if (c)
            *c = '\0';
        char *s = ms_text_trim(line);
        if (!*s)
            continue;
        if (s[0] == '[') {
            char *e = strchr(s, ']');
            if (!e || *ms_text_trim(e + 1)) {
                snprintf(err, errlen, "%s:%u: bad section header '%s'", name, lineno, s);
                return -1;
            }
            *e = '\0';
            char *sn = ms_text_trim(s + 1);
            if (!strcmp(sn, "vehicle"))
                sec = 0;
            else if (!strcmp(sn, "tire"))
                sec = MS_MAX_AXLES + 1;
            else if (!strcmp(sn, "layout"))
                sec = MS_MAX_AXLES + 2;
            else if (!strncmp(sn, "axle", 4) && sn[4] >= '1' && sn[4] <= '0' + MS_MAX_AXLES && !sn[5])
                sec = sn[4] - '0';
            else {
                snprintf(err, errlen, "%s:%u: unknown section [%s] (allowed: vehicle, axle1..axle%d, tire, layout)",
                         name, lineno, sn, MS_MAX_AXLES);
                return -1;
            }
            if (seen_sec[sec]) {
                snprintf(err, errlen, "%s:%u: section [%s] given twice", name, lineno, sn);
                return -1;
            }
            seen_sec[sec] = 1;
            continue;
        }
        char *key, *val;
        if (ms_text_key_value(s, &key, &val) != 0) {
            snprintf(err, errlen, "%s:%u: expected 'key = value', got '%s'", name, lineno, s);
            return -1;
        }
        if (sec < 0) {
            snprintf(err, errlen, "%s:%u: key '%s' before any [section]", name, lineno, key);
            return -1;
        }
        if (sec == MS_MAX_AXLES + 1) {
            if (strcmp(key, "file")) {
                snprintf(err, errlen, "%s:%u: unknown key '%s' in [tire] (allowed: file)", name, lineno, key);
                return -1;
            }
            if (tire_file[0]) {
                snprintf(err, errlen, "%s:%u: [tire] file given twice", name, lineno);
                return -1;
            }
            if (!*val || strlen(val) >= sizeof tire_file) {
                snprintf(err, errlen, "%s:%u: [tire] file: bad file name", name, lineno);
                return -1;
            }
            snprintf(tire_file, sizeof tire_file, "%s", val);
            continue;
        }
        double d;
        if (ms_text_number(val, &d) != 0) {
            snprintf(err, errlen, "%s:%u: %s = '%s' is not a number (allowed: a decimal number)", name, lineno,
                     key, val);
            return -1;
        }
        if (sec == MS_MAX_AXLES + 2) {
            int i = -1;
            for (int k = 0; k < MS_VEH_LAYOUT_KEYS; k++)
                if (!strcmp(key, layout_keys[k]))
                    i = k;
            if (i < 0) {
                snprintf(err, errlen, "%s:%u: unknown key '%s' in [layout] (allowed: overhang_front_m, "
                         "overhang_rear_m, wheel_gap_m)", name, lineno, key);
                return -1;
            }
            if (lay.has[i]) {
                snprintf(err, errlen, "%s:%u: layout.%s given twice", name, lineno, key);
                return -1;
            }
            if (out_of_range(name, lineno, "layout.", key, val, d, err, errlen))
                return -1;
            lay.has[i] = true;
            lay.value[i] = d;
            continue;
        }
        if (sec == 0) {
            if (!strcmp(key, "n_axles")) {
                if (!(d >= 2.0 && d <= (double)MS_MAX_AXLES) || d != (double)(int)d) {
                    snprintf(err, errlen, "%s:%u: n_axles = %s (allowed: integer 2..%d)", name, lineno, val,
                             MS_MAX_AXLES);
                    return -1;
                }
                if (seen_veh[N_VEH]) {
                    snprintf(err, errlen, "%s:%u: n_axles given twice", name, lineno);
                    return -1;
                }
                seen_veh[N_VEH] = 1;
                n_axles = (int)d;
                v.n_axles = (uint8_t)n_axles;
                continue;
            }
            int i = find(veh_keys, N_VEH, key);
            if (i < 0) {
                snprintf(err, errlen, "%s:%u: unknown key '%s' in [vehicle]", name, lineno, key);
                return -1;
            }
            if (seen_veh[i]) {
                snprintf(err, errlen, "%s:%u: %s given twice", name, lineno, key);
                return -1;
            }
            if (out_of_range(name, lineno, "", key, val, d, err, errlen))
                return -1;
            seen_veh[i] = 1;
            *(ms_real *)(void *)((char *)&v + veh_keys[i].off) = (ms_real)d;
        } else {
            int i = find(axle_keys, N_AXK, key);
            if (i < 0) {
                snprintf(err, errlen, "%s:%u: unknown key '%s' in [axle%d]", name, lineno, key, sec);
                return -1;
            }
            if (seen_ax[sec - 1][i]) {
                snprintf(err, errlen, "%s:%u: axle%d.%s given twice", name, lineno, sec, key);
                return -1;
            }
            char where[16];
            snprintf(where, sizeof where, "axle%d.", sec);
            if (out_of_range(name, lineno, where, key, val, d, err, errlen))
                return -1;
            seen_ax[sec - 1][i] = 1;
            *(ms_real *)(void *)((char *)&v.axle[sec - 1] + axle_keys[i].off) = (ms_real)d;
        }
    }
    if (n_axles < 0) {
        snprintf(err, errlen, "%s: missing key n_axles in [vehicle]", name);
        return -1;
    }
    for (size_t i = 0; i < N_VEH; i++) {
        if (!seen_veh[i]) {
            snprintf(err, errlen, "%s: missing key %s in [vehicle]", name, veh_keys[i].key);
            return -1;
        }
    }
    for (int a = 0; a < MS_MAX_AXLES; a++) {
        if (a >= n_axles) {
            if (seen_sec[a + 1]) {
                snprintf(err, errlen, "%s: section [axle%d] but n_axles = %d", name, a + 1, n_axles);
                return -1;
            }
            continue;
        }
        for (size_t i = 0; i < N_AXK; i++) {
            if (!seen_ax[a][i]) {
                snprintf(err, errlen, "%s: missing key %s in [axle%d]", name, axle_keys[i].key, a + 1);
                return -1;
            }
        }
    }
    if (tire_file[0]) {
        char path[4096];
        int len;
        if (tire_file[0] == '/' || !base_dir || !*base_dir)
            len = snprintf(path, sizeof path, "%s", tire_file);
        else
            len = snprintf(path, sizeof path, "%s/%s", base_dir, tire_file);
        if (len < 0 || (size_t)len >= sizeof path) {
            snprintf(err, errlen, "%s: [tire] file: path longer than %zu bytes", name, sizeof path - 1);
            return -1;
        }
        if (ms_tirfile_load(path, &v.tire, err, errlen) != 0)
            return -1;
    }
    ms_vehicle_error ve;
    if (ms_vehicle_check(&v, &ve) != MS_VEH_OK) {
        double val = 0.0;
        if (ve.code == MS_VEH_E_TIRE) {
            snprintf(err, errlen, "%s: tire parameter %s out of range", name, ve.field ? ve.field : "?");
        } else if (ve.field && ms_vehicle_param_get(&v, ve.field, &val) == 0) {
            snprintf(err, errlen, "%s: %s = %g is out of range (%s)", name, ve.field, val,
                     ms_vehicle_status_name(ve.code));
        } else {
            snprintf(err, errlen, "%s: %s: %s", name, ve.field ? ve.field : "?", ms_vehicle_status_name(ve.code));
        }
        return -1;
    }
    *p = v;
    if (lay_out)
        *lay_out = lay;
    return 0;
}

int ms_vehfile_parse(const char *text, const char *name, const char *base_dir,
                     ms_vehicle_params *p, char *err, size_t errlen)
{
    return parse_any(text, name, base_dir, p, NULL, err, errlen);
}

int ms_vehfile_parse_layout(const char *text, const char *name, const char *base_dir, ms_vehicle_params *p,
                            ms_veh_layout *lay, char *err, size_t errlen)
{
    return parse_any(text, name, base_dir, p, lay, err, errlen);
}

static int load_any(const char *path, ms_vehicle_params *p, ms_veh_layout *lay, char *err, size_t errlen)
{
    char *text = ms_read_text_file(path, err, errlen);
    if (!text)
        return -1;
    char vis[512];
    ms_text_visible(path, vis, sizeof vis);
    char dir[4096];
    if (strlen(path) >= sizeof dir) {
        snprintf(err, errlen, "%s: path longer than %zu bytes", vis, sizeof dir - 1);
        free(text);
        return -1;
    }
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    else
        snprintf(dir, sizeof dir, ".");
    int rc = parse_any(text, vis, dir, p, lay, err, errlen);
    free(text);
    return rc;
}

int ms_vehfile_load(const char *path, ms_vehicle_params *p, char *err, size_t errlen)
{
    return load_any(path, p, NULL, err, errlen);
}

int ms_vehfile_load_layout(const char *path, ms_vehicle_params *p, ms_veh_layout *lay, char *err, size_t errlen)
{
    return load_any(path, p, lay, err, errlen);
}

int ms_vehfile_write(const char *path, const ms_vehicle_params *p, const char *tire_file,
                     char *err, size_t errlen)
{
    ms_atomic_file af;
    if (ms_atomic_open(&af, path) != 0) {
        snprintf(err, errlen, "%s: cannot create: %s", path, ms_atomic_strerror(errno));
        return -1;
    }
    FILE *f = af.f;
    fprintf(f, "# multisteer vehicle file (keys: docs/model.md)\n[vehicle]\nn_axles = %u\n", (unsigned)p->n_axles);
    for (size_t i = 0; i < N_VEH; i++)
        fprintf(f, "%s = %.17g\n", veh_keys[i].key,
                (double)*(const ms_real *)(const void *)((const char *)p + veh_keys[i].off));
    for (unsigned a = 0; a < p->n_axles && a < MS_MAX_AXLES; a++) {
        fprintf(f, "\n[axle%u]\n", a + 1);
        for (size_t i = 0; i < N_AXK; i++)
            fprintf(f, "%s = %.17g\n", axle_keys[i].key,
                    (double)*(const ms_real *)(const void *)((const char *)&p->axle[a] + axle_keys[i].off));
    }
    if (tire_file)
        fprintf(f, "\n[tire]\nfile = %s\n", tire_file);
    if (ms_atomic_commit(&af) != 0) {
        snprintf(err, errlen, "%s: write failed: %s", path, ms_atomic_strerror(errno));
        return -1;
    }
    return 0;
}
