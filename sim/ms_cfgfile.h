/* ms_cfgfile.h - the steering-configuration file: a vehicle's maximum wheel angles.
 *
 * What steeropt writes for its best individual and `steersim --config FILE`
 * reads back.  Plain text, one `key = value` per line, `#` starts a comment:
 *
 *     format = multisteer-maxangles 1
 *     axles = 4
 *     # left turn, thesis signs (METHOD.md 1.1), degrees, at most 3 decimals
 *     L1 = -27.0
 *     ...            (L1..Ln, then R1..Rn in any order; every one exactly once)
 *     R4 = 23.0
 *
 * Keys other than format/axles/Lk/Rk are allowed when they start with `x_`
 * (provenance written by steeropt: x_fitness, x_seed, ...) and are ignored.
 * Angles are in the thesis's sign convention (front axles negative for a left
 * turn) because that is how every table of the method is written; the one
 * conversion to ISO signs is ms_config_from_thesis_mdeg().
 */
#ifndef MS_CFGFILE_H
#define MS_CFGFILE_H

#include <stddef.h>
#include <stdint.h>

#include "ms_config.h"

#define MS_CFGFILE_VERSION 1

typedef struct {
    uint8_t n_axles;                        /* 1..MS_MAX_AXLES */
    int32_t thesis_mdeg[2 * MS_MAX_AXLES];  /* L1..Ln, R1..Rn, millidegrees, thesis signs */
} ms_maxangles;

/* Parse the text of a configuration file (name is used in messages); 0 on success, else -1
 * and a message naming line, key, value and what is allowed in err. */
int ms_cfgfile_parse(const char *text, const char *name, ms_maxangles *out, char *err, size_t err_len);

/* Read and parse a file; 0 on success, else -1 with a message in err. */
int ms_cfgfile_load(const char *path, ms_maxangles *out, char *err, size_t err_len);

/* Write a configuration (temp + rename); extra_lines (may be NULL) are written verbatim
 * after the header and must each be a comment or an x_ key.  0 on success, -1 with errno. */
int ms_cfgfile_write(const char *path, const ms_maxangles *a, const char *extra_lines);

/* Angles as a gene vector in degrees (L1..Ln, R1..Rn). */
void ms_maxangles_to_deg(const ms_maxangles *a, double *deg);

/* The original configuration of METHOD.md 1.1 (thesis signs). */
extern const ms_maxangles ms_maxangles_original;

#endif
