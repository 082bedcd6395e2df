/* ms_sweep_csv.h - the reader of a steeropt sweep's sweep.csv as `steeropt front --sweep FILE` takes
 * it: each row's bias b1 and eight maximum angles (the figures between them are recomputed).
 *
 * The header line starts "b1,radius_mm,max_slip_deg,"; every other non-blank line is the 14
 * comma-separated columns b1,radius_mm,max_slip_deg,fitness,dlc_cost_mm,dlc_passed,L1..L4,R1..R4,
 * each a decimal number (ms_text_number; a column that is not one is named): b1 in 0..1, the angles
 * each inside its gene's bounds and on its grid of the turning problem given (Table 4.2, 0.1 deg).
 * An error names the file, the line, the value or field and what is allowed.
 */
#ifndef MS_SWEEP_CSV_H
#define MS_SWEEP_CSV_H

#include <stddef.h>
#include <stdint.h>

#include "ms_ga.h"

#define MS_SWEEP_CSV_GENES 8

/* One row: its bias and its angles (deg, thesis signs, as the turning problem's genes). */
typedef struct {
    double b1;
    double genes[MS_SWEEP_CSV_GENES];
} ms_sweep_config;

/* Parse text (NUL-terminated), named name in messages, into out[0 .. *n - 1] (at most max rows, at
 * least one); the angles checked against turn (8 genes: bounds and grid).  0, or -1 with err. */
int ms_sweep_csv_parse(const char *text, const char *name, const ms_ga_problem *turn, ms_sweep_config *out,
                       uint32_t max, uint32_t *n, char *err, size_t errlen);

/* ms_sweep_csv_parse on the file at path (read under the input policy); 0, or -1 with err. */
int ms_sweep_csv_read(const char *path, const ms_ga_problem *turn, ms_sweep_config *out, uint32_t max, uint32_t *n,
                      char *err, size_t errlen);

#endif
