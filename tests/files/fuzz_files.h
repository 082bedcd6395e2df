/* fuzz_files.h - shared by the file-reader fuzz targets (tests/files/fuzz_*.c).
 *
 * Each target defines ms_fuzz_<reader>(data, size), 1 when the reader
 * accepted the input, 0 when it refused it: the bytes go through the
 * same steps as a file read by the program (ms_text_check_bytes, the byte half
 * of the file-input policy, then the reader's parser) and every property
 * checked aborts when violated, so a crash report means a real bug (or UB
 * under UBSan).  Built with -DMS_LIBFUZZER, a target is a libFuzzer entry
 * point (tests/files/fuzz_files.sh); without it, build/tests/files/fuzz_files_replay
 * runs the committed corpus (tests/files/corpus/<reader>/) through all of them. */
#ifndef FUZZ_FILES_H
#define FUZZ_FILES_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define REQUIRE(c) do { if (!(c)) abort(); } while (0)

/* The input as a NUL-terminated string (caller frees); NULL when out of memory. */
static inline char *fuzz_text(const uint8_t *d, size_t n)
{
    char *t = malloc(n + 1u);
    if (t) {
        if (n)
            memcpy(t, d, n);
        t[n] = '\0';
    }
    return t;
}

/* A refusal has a message, and the message carries no control byte but TAB
 * (the input's were refused before parsing, the readers add none). */
static inline void fuzz_message_ok(const char *err, size_t cap)
{
    const size_t n = strnlen(err, cap);
    REQUIRE(n > 0 && n < cap);
    for (size_t i = 0; i < n; i++)
        REQUIRE(((unsigned char)err[i] >= 0x20 || err[i] == '\t') && err[i] != 0x7f);
}

int ms_fuzz_veh(const uint8_t *data, size_t size);
int ms_fuzz_tir(const uint8_t *data, size_t size);
int ms_fuzz_cfg(const uint8_t *data, size_t size);
int ms_fuzz_ckpt(const uint8_t *data, size_t size);
int ms_fuzz_nodecfg(const uint8_t *data, size_t size);

#endif
