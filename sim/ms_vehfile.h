/* ms_vehfile.h - vehicle parameter files (plain text, [sections], key = value).
 *
 *   [vehicle]  whole-vehicle keys (names of ms_vehicle_params, units in the name)
 *   [axle1] .. [axleN]  per-axle keys (ms_axle_params)
 *   [tire]     file = name.tir  (relative to the vehicle file's directory), optional
 *   [layout]   the bounds of an axle-position study (steeropt axles), optional, each key
 *              optional: overhang_front_m, overhang_rear_m, wheel_gap_m (0 .. 10 m); not
 *              model parameters (the model never reads them; docs/model.md)
 * '#' and ';' start comments.  Every key the model uses must be present exactly
 * once; unknown keys are rejected (a misspelt key must not silently fall back).
 */
#ifndef MS_VEHFILE_H
#define MS_VEHFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_vehicle.h"

/* The [layout] section's keys as read: has[i] false for a key the file does not give.
 * Order: overhang_front_m, overhang_rear_m, wheel_gap_m. */
#define MS_VEH_LAYOUT_KEYS 3
typedef struct {
    bool has[MS_VEH_LAYOUT_KEYS];
    double value[MS_VEH_LAYOUT_KEYS];
} ms_veh_layout;

/* Parse a vehicle file into *p (tire left untouched unless [tire] file = is given,
 * then that .tir is loaded).  Returns 0, or -1 with "file:line: why" in err. */
int ms_vehfile_load(const char *path, ms_vehicle_params *p, char *err, size_t errlen);

/* Parse from a string (name used in messages); tire file paths relative to base_dir. */
int ms_vehfile_parse(const char *text, const char *name, const char *base_dir,
                     ms_vehicle_params *p, char *err, size_t errlen);

/* ms_vehfile_load / ms_vehfile_parse that also return the [layout] section in *lay (set on success). */
int ms_vehfile_load_layout(const char *path, ms_vehicle_params *p, ms_veh_layout *lay, char *err, size_t errlen);
int ms_vehfile_parse_layout(const char *text, const char *name, const char *base_dir, ms_vehicle_params *p,
                            ms_veh_layout *lay, char *err, size_t errlen);

/* The physical range a vehicle file allows for key ("mass_kg", "axle2.x_m")
 * into *lo, *hi; -1 when key has none (n_axles, tire keys). */
int ms_vehfile_range(const char *key, double *lo, double *hi);

/* Set one parameter by its file key: "mass_kg", "axle2.x_m", "tire.LKY", ...
 * Returns 0, or -1 when the key is unknown (value not range-checked here:
 * ms_vehicle_check does that). */
int ms_vehicle_param_set(ms_vehicle_params *p, const char *key, double value);

/* Read one parameter by its file key into *value; -1 when unknown. */
int ms_vehicle_param_get(const ms_vehicle_params *p, const char *key, double *value);

/* Number of vehicle keys for n_axles axles (n_axles, [vehicle] keys, axleN.* keys). */
size_t ms_vehicle_param_count(uint8_t n_axles);

/* The i-th vehicle key into buf ("mass_kg", "axle2.x_m"); -1 when i is out of range. */
int ms_vehicle_param_name(uint8_t n_axles, size_t i, char *buf, size_t len);

/* Write *p as a vehicle file whose [tire] section references tire_file (may be
 * NULL: no [tire] section); temp file + rename.  Returns 0 or -1 with err. */
int ms_vehfile_write(const char *path, const ms_vehicle_params *p, const char *tire_file,
                     char *err, size_t errlen);

#endif
