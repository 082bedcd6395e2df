/* ms_tirfile.h - PAC2002 .tir tire property files (the keys ms_tire.h uses).
 *
 * Sections in [BRACKETS], `KEY = value` with optional '$' comments, as the
 * tire suppliers and multi-body tools write them.  Keys the model does not use
 * are ignored; a used key that is missing or not a number makes the load fail
 * naming that key.  FILE_TYPE must be 'tir' and FILE_FORMAT / PROPERTY_FILE_FORMAT
 * must name PAC2002 (or MF_05 / PAC2002 compatible) when present.
 */
#ifndef MS_TIRFILE_H
#define MS_TIRFILE_H

#include <stddef.h>

#include "ms_textfile.h"  /* ms_read_text_file, for the readers of .tir paths */
#include "ms_tire.h"

/* Load a .tir file into *tp.  Returns 0, or -1 with "file:line: why" in err. */
int ms_tirfile_load(const char *path, ms_tire_params *tp, char *err, size_t errlen);

/* Parse .tir text (name used in messages) into *tp (output only, written on success). */
int ms_tirfile_parse(const char *text, const char *name, ms_tire_params *tp, char *err, size_t errlen);

/* Set one coefficient by its .tir key (case-insensitive, e.g. "LKY"); -1 when unknown. */
int ms_tire_param_set(ms_tire_params *tp, const char *key, double value);

/* Read one coefficient by its .tir key; -1 when unknown. */
int ms_tire_param_get(const ms_tire_params *tp, const char *key, double *value);

/* Number of coefficients the model reads from a .tir file, and the i-th key. */
size_t ms_tire_param_count(void);
const char *ms_tire_param_name(size_t i);

#endif
