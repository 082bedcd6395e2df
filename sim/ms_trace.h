/* ms_trace.h - caller-sized time-series recorder of a maneuver + CSV writer.
 *
 * The caller supplies the sample buffer; the recorder keeps one sample every
 * interval_s of simulated time and counts what did not fit (never allocates).
 */
#ifndef MS_TRACE_H
#define MS_TRACE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_maneuver.h"

/* A recorded sample is the maneuver's sample (ms_maneuver.h). */
typedef ms_sample ms_trace_sample;

typedef struct {
    ms_trace_sample *buf;       /* caller's storage */
    size_t capacity;            /* samples buf holds */
    size_t n;                   /* samples recorded */
    size_t dropped;             /* samples that did not fit */
    double interval_s;          /* sampling interval, >= 0 (0 = every call) */
    double next_t_s;            /* next sample due at or after this time */
    uint8_t n_axles;            /* wheels written to CSV: 2 * n_axles */
} ms_trace;

/* Attach the caller's buffer; interval_s < 0 is treated as 0. */
void ms_trace_init(ms_trace *tr, ms_trace_sample *buf, size_t capacity, double interval_s, uint8_t n_axles);

/* Forget the samples, keep buffer and interval. */
void ms_trace_reset(ms_trace *tr);

/* Record the sample if one is due at s->t_s. */
void ms_trace_record(ms_trace *tr, const ms_sample *s);

/* The recorder as an observer of a maneuver (ms_maneuver_run): every sample
 * due; tr NULL gives an observer that watches nothing. */
ms_maneuver_observer ms_trace_observer(ms_trace *tr);

/* Write the samples as CSV (header names units) to path via a temp file + rename.
 * Returns 0, or -1 with a message in err (never a half-written file). */
int ms_trace_write_csv(const ms_trace *tr, const char *path, char *err, size_t errlen);

#endif
