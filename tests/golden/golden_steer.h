/* golden_steer.h - golden vectors of the steering core, portable generator.
 *
 * ms_golden_steer_emit() builds a fixed set of configurations and input
 * sequences from a small integer PRNG, runs the steering core on them and
 * hands one text line per vector to emit_line (NUL-terminated, without a
 * newline).  The text is integers only, formatted here without printf, so an
 * ECU harness (Cortex-M under QEMU, semihosting puts) reproduces it with no
 * stdio, malloc or float.  tests/golden/steer_golden.txt is the committed
 * output (each line followed by '\n'); build/tests/test_golden_steer compares
 * against it byte for byte and `--write` regenerates it.
 *
 * Line formats (fields separated by one space):
 *   golden_steer v1                                     header
 *   cfg <id> n=<axles> step_us=<> dto=<> sto=<> vmax=<> fade=<start>,<end>,<hyst>
 *       [aws=<strategy>,<inphase_start>,<inphase_end>,<inphase_gain>]   (a strategy other than the fade)
 *       axle=<x_mm>,<track_mm>,<steered>,<lso>,<max_in>,<max_out>,<mechL>,<mechR>,<slewL>,<slewR> ...
 *   v <id> <k> <now_us> <kind> <demand> <demand_time_us> <speed_valid> <speed_mps>
 *       <speed_time_us> <mapping> : <status_hex> <rear_authority> <angle L1> <angle R1> ...
 *   v <id> <k> <now_us> null : ...                     a step called with in == NULL
 *   checksum <fnv1a32 of every preceding line and its '\n', hex> lines=<count>
 * Angles and demands are raw Q2.29, speeds raw Q15.16, as signed decimals.
 */
#ifndef GOLDEN_STEER_H
#define GOLDEN_STEER_H

#include <stdbool.h>
#include <stdint.h>

#include "ms_steer.h"

/* Emit the whole golden table, one call of emit_line per line, in order. */
void ms_golden_steer_emit(void (*emit_line)(void *ctx, const char *line), void *ctx);

/* The table's configurations and inputs, handed to a visitor instead (the
 * ECU bench replays them through the node to find its worst period): cfg once
 * per configuration (init_ok: ms_steer_init accepted it; no steps follow
 * otherwise), then step once per input in order (in == NULL once, as in the
 * table). */
typedef struct {
    void (*cfg)(void *ctx, unsigned id, const ms_steer_cfg *c, const ms_steer_params *p, bool init_ok);
    void (*step)(void *ctx, unsigned id, unsigned k, uint32_t now_us, const ms_steer_input *in);
    void *ctx;
} ms_golden_steer_visitor;

void ms_golden_steer_visit(const ms_golden_steer_visitor *v);

#endif
