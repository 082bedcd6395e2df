/* ms_sweep_runs.h - the reader of steeropt sweep's sweep_runs.txt: a sweep's settings and the runs
 * of the biases done so far, which `steeropt merge` joins across the shards of one sweep.
 *
 * Line 1 is "multisteer-sweep-runs 1"; then the header (the lines that make the sweep, compared
 * between shards byte for byte):
 *   vehicle builtin|PATH
 *   ga POP SELECTION PAIRING MATING MUTATION RATE ELITE TOURNAMENT MAX_GEN STALL_GEN AVG AVG_TARGET
 *      BEST BEST_TARGET SBX_ETA PM_ETA SEED
 *   seeds K / lane_basis width|track / dlc_gens N / dlc_b1 0|1 S / biases N B1 .. BN
 * then "shard I/N", one record per bias run
 *   run B RADIUS_MM MAX_SLIP_DEG FITNESS DLC_COST_MM DLC_PASSED G1 .. G8
 * and "end" last.  Integers are decimal (digits only), doubles C99 hex floats as %a writes them
 * (FITNESS may be -inf, DLC_COST_MM nan when the lane change could not run).  An error names the
 * file, the line, the field, its value and what is allowed.  The writer is steeropt sweep's
 * (targets/desktop/steeropt_sweep.c).
 */
#ifndef MS_SWEEP_RUNS_H
#define MS_SWEEP_RUNS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_ga.h"
#include "ms_shard.h"

#define MS_SWEEP_RUNS_MAGIC "multisteer-sweep-runs 1"
#define MS_SWEEP_MAX_BIASES 32
#define MS_SWEEP_VEHICLE_MAX 4200   /* bytes of the vehicle path, its NUL included */

/* One bias's run. */
typedef struct {
    double radius_mm, max_slip_deg, fitness, dlc_cost_mm;
    int dlc_passed;
    double genes[8];
} ms_sweep_run;

/* The settings of the header. */
typedef struct {
    char vehicle[MS_SWEEP_VEHICLE_MAX];   /* "builtin" or the vehicle file's path */
    ms_ga_settings ga;                    /* only the fields the header holds are set */
    uint64_t seeds, dlc_gens;
    bool lane_track, dlc_b1_given;
    double dlc_b1;
    int n_biases;
    double b1[MS_SWEEP_MAX_BIASES];
} ms_sweep_settings;

/* Parse text (NUL-terminated), named name in messages: the header lines into hdr[hdr_cap] (each
 * with its line end), the shard into *sh and, unless header_only, every run into runs[B - 1] with
 * done[B - 1] set (B in 1..n_biases, the shard's, not done before: a bias run twice or by another
 * shard is refused); the file must end with "end".  0, or -1 with the reason in err. */
int ms_sweep_runs_parse(const char *text, const char *name, int header_only, char *hdr, size_t hdr_cap, ms_shard *sh,
                        int n_biases, ms_sweep_run *runs, int *done, char *err, size_t errlen);

/* ms_sweep_runs_parse on the file at path (read under the input policy). */
int ms_sweep_runs_read(const char *path, int header_only, char *hdr, size_t hdr_cap, ms_shard *sh, int n_biases,
                       ms_sweep_run *runs, int *done, char *err, size_t errlen);

/* The settings of a header as ms_sweep_runs_parse returns it (hdr), named name; 0, or -1 with err. */
int ms_sweep_runs_settings(const char *hdr, const char *name, ms_sweep_settings *st, char *err, size_t errlen);

#endif
