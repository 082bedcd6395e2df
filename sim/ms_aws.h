/* ms_aws.h - the steering strategy (the rear axles' speed schedule of the
 * steering core, ms_steer_params' aws_* fields) as text: named strategies,
 * the node-configuration keys that carry it, a one-line description.
 *
 * Named strategies (--strategy NAME; aws_strategy = NAME in a node
 * configuration file), speeds rising (falling: every threshold lowered by the
 * hysteresis):
 *   fade       counter-phase, faded out 20 -> 40 km/h, 3 km/h (the default, ms_steer_params_default)
 *   fade-low   counter-phase only when manoeuvring: faded out 5 -> 15 km/h, 2 km/h
 *   fade-high  counter-phase faded out 60 -> 100 km/h, 3 km/h (still half at 80 km/h)
 *   phase      counter-phase faded out 20 -> 40 km/h, then in phase 40 -> 60 km/h to a
 *              quarter of the counter-phase angle (ms_steer_params_phase)
 *   locked     the rear axles never steer (ms_steer_params_locked)
 *
 * Node-configuration keys (sim/ms_nodecfg.h; every one optional):
 *   aws_strategy = NAME                 one of the names above: sets every aws_* field
 *   aws_fade_start_kmh = 20             then these replace single fields, in any order
 *   aws_fade_end_kmh = 40               (km/h, 0..300, at most 3 decimals)
 *   aws_hysteresis_kmh = 3
 *   aws_inphase_start_kmh = 40          (phase only)
 *   aws_inphase_end_kmh = 60            (phase only)
 *   aws_inphase_gain = 0.25             (phase only; (0, 1], at most 6 decimals)
 * The result must satisfy ms_steer_params_validate; the message names the key.
 * Speeds convert exactly as the core's defaults do (MS_Q16_KMH_MILLI), so a
 * file naming a strategy gives the core's parameters bit for bit.
 */
#ifndef MS_AWS_H
#define MS_AWS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "ms_steer.h"

/* Set the aws_* fields of *par to the named strategy; 0, or -1 for an unknown name. */
int ms_aws_preset(const char *name, ms_steer_params *par);

/* The names, comma-separated ("fade, fade-low, fade-high, phase, locked"). */
const char *ms_aws_preset_names(void);

/* Static name of a strategy kind ("fade", "phase", "locked"; "?" otherwise). */
const char *ms_aws_kind_name(ms_aws_strategy s);

/* The name of the preset whose aws_* fields equal par's, or NULL (a custom schedule). */
const char *ms_aws_preset_of(const ms_steer_params *par);

#define MS_AWS_N_KEYS 7u

/* The aws_* keys of one node-configuration file, gathered before they apply
 * (so the result does not depend on their order). */
typedef struct {
    unsigned line[MS_AWS_N_KEYS];   /* line of each key, 0 = not given */
    char preset[16];                /* aws_strategy's name */
    int32_t milli[MS_AWS_N_KEYS];   /* speeds in km/h x 1000, the gain x 1e6 */
} ms_aws_keys;

/* Start with no key given. */
void ms_aws_keys_init(ms_aws_keys *k);

/* True when key is one of the aws_* keys (its index in *idx). */
bool ms_aws_is_key(const char *key, unsigned *idx);

/* Read the value of key idx given on line `line`; field ("file:line: key")
 * prefixes every message.  0, or -1 with the message in err (a key given
 * twice, an unknown name, a number out of range or with too many decimals). */
int ms_aws_keys_parse(ms_aws_keys *k, unsigned idx, unsigned line, const char *val, const char *field, char *err,
                      size_t errlen);

/* Apply the gathered keys to *par (the named strategy first, then the single
 * fields) and check the schedule (ms_steer_params_validate); name (the file)
 * prefixes a message naming the key at fault.  0, or -1 with *par unchanged. */
int ms_aws_keys_apply(const ms_aws_keys *k, ms_steer_params *par, const char *name, char *err, size_t errlen);

/* A one-line description: "phase: counter-phase 1 -> 0 over 20..40 km/h, in phase 0 -> -0.25 over
 * 40..60 km/h, hysteresis 3 km/h". */
void ms_aws_describe(const ms_steer_params *par, char *buf, size_t n);

/* key=value lines of the strategy: <prefix>strategy=, <prefix>fade_start_kmh=, ... */
void ms_aws_print(FILE *f, const char *prefix, const ms_steer_params *par);

/* A program's steering strategy from its command line: --strategy NAME (one of
 * the names above; strategy may be NULL) or --node-config FILE (steerd's node
 * settings, sim/ms_nodecfg.h: its aws_* keys and timeouts replace *par's, its
 * max_angles_mdeg, if given, go to mdeg[2 n_axles] with *had_angles set, an
 * error when angles_given (--angles or --config) already gave them;
 * node_config may be NULL), not both; with neither *par is unchanged.  0, or -1
 * with a message naming the option in err. */
int ms_aws_from_args(const char *strategy, const char *node_config, unsigned n_axles, bool angles_given,
                     ms_steer_params *par, int32_t *mdeg, bool *had_angles, char *err, size_t errlen);

/* The rear authority the schedule gives at a steady speed (rising branch),
 * as the core computes it (a fresh core at that speed), as a double. */
double ms_aws_authority_at(const ms_steer_params *par, double speed_mps);

#endif
