/* ms_nodecfg.h - the steering node's settings file (steerd --node-config).
 *
 * Plain text, one `key = value` per line, `#` starts a comment, read under the
 * file-input policy of sim/ms_textfile.h (regular file, at most 4 MiB, bytes
 * checked, lines of at most 1023 characters, never split):
 *
 *     demand_timeout_us = 50000      # 1000..10000000
 *     speed_timeout_us = 50000       # 1000..10000000
 *     max_delta = 2                  # E2E: largest accepted counter step, 1..15
 *     heartbeat_period_us = 100000   # 1000..10000000
 *     max_angles_mdeg = L1,..,Ln,R1,..,Rn   # thesis signs, mdeg (sim/ms_steercfg.h policy)
 *
 * Every key is optional and at most once; a key given overrides the value
 * passed in.  Unknown keys are errors.  Integers are decimal digits only.
 */
#ifndef MS_NODECFG_H
#define MS_NODECFG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ms_node.h"
#include "ms_steer.h"

/* Read path: the keys it gives replace the fields of *par and *ncfg; a
 * max_angles_mdeg line fills mdeg[2 * n_axles] and sets *had_angles.  0, or -1
 * with "path:line: key: ..." (or why the file cannot be read) in err. */
int ms_nodecfg_load(const char *path, unsigned n_axles, ms_steer_params *par, ms_node_cfg *ncfg, int32_t *mdeg,
                    bool *had_angles, char *err, size_t errlen);

/* The same on the text of a settings file (name used in messages); the
 * outputs are written only on success. */
int ms_nodecfg_parse(const char *text, const char *name, unsigned n_axles, ms_steer_params *par, ms_node_cfg *ncfg,
                     int32_t *mdeg, bool *had_angles, char *err, size_t errlen);

#endif
