/* golden_codec.h - a portable golden-vector emitter for the CAN codec and E2E.
 *
 * Encodes and decodes a fixed, deterministic set of messages and E2E checks
 * and emits one text line per result, with exact integers formatted here (no
 * stdio, no malloc, no float): the same lines on x86-64, -m32 and a Cortex-M
 * under QEMU.  tests/golden/codec_golden.txt holds the committed output;
 * build/tests/golden/test_golden_codec compares byte for byte.
 */
#ifndef MS_GOLDEN_CODEC_H
#define MS_GOLDEN_CODEC_H

/* Call emit_line(ctx, line) once per golden line (line without '\n', valid during the call). */
void ms_golden_codec_emit(void (*emit_line)(void *ctx, const char *line), void *ctx);

#endif
