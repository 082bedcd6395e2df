/* fuzz_files.h - shared by the file-reader fuzz targets (tests/files/fuzz_*.c).
 *
 * Each target defines ms_fuzz_<reader>(data, size), 1 when the reader
 * accepted the input, 0 when it refused it: the bytes go through the
 * same steps as a file read by the program (ms_text_check_bytes, the byte half
 * of the file-input policy, then the reader's parser) and every property
 * checked aborts when violated, so a crash report means a real bug (or UB
 * under UBSan).  Built with -DMS_LIBFUZZER, a target is a libFuzzer entry
 * point (tests/files/fuzz_files.sh; MS_FUZZ_ENTRY below); without it,
 * build/tests/files/fuzz_files_replay runs the committed corpus (tests/files/corpus/<reader>/)
 * through all of them. */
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

/* For the checkpoint-style readers (ms_ckpt_verify's framing): data[1..] cut before its last
 * "end " line (if any), ended by a line end and resealed with the format's checksum (FNV-1a 64,
 * written here from ms_ckpt.h's rule, not with its code), so the fuzzer reaches the record checks
 * behind the checksum.  A malloc'd string of *len bytes, or NULL. */
static inline char *fuzz_resealed(const uint8_t *data, size_t size, size_t *len)
{
    const char *in = (const char *)data + 1;
    size_t body = size - 1;
    for (size_t i = body; i-- > 0;)
        if (in[i] == '\n' && i + 5 <= size - 1 && !memcmp(in + i + 1, "end ", 4)) {
            body = i + 1;
            break;
        }
    char *out = malloc(body + 40);
    if (!out)
        return NULL;
    if (body)
        memcpy(out, in, body);
    if (body > 0 && out[body - 1] != '\n')
        out[body++] = '\n';
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < body; i++) {
        h ^= (unsigned char)out[i];
        h *= 1099511628211ull;
    }
    static const char hex[] = "0123456789abcdef";
    memcpy(out + body, "end ", 4);
    for (int k = 0; k < 16; k++)
        out[body + 4 + (size_t)k] = hex[(h >> (60 - 4 * k)) & 15u];
    out[body + 20] = '\n';
    out[body + 21] = '\0';
    *len = body + 21;
    return out;
}

/* The input of a target: as it is, or resealed (fuzz_resealed) when resealable and it starts with
 * 'R'; *len its length.  A malloc'd string, or NULL. */
static inline char *fuzz_input(const uint8_t *data, size_t size, int resealable, size_t *len)
{
    *len = size;
    return resealable && size > 0 && data[0] == 'R' ? fuzz_resealed(data, size, len) : fuzz_text(data, size);
}

/* A copy of the first n bytes of t, NUL-terminated (a second parse of an input a parser cuts). */
static inline char *fuzz_copy(const char *t, size_t n)
{
    return fuzz_text((const uint8_t *)t, n);
}

/* The libFuzzer entry point of a target (defined only when built with -DMS_LIBFUZZER); written
 * after the target, without a semicolon. */
#ifdef MS_LIBFUZZER
#define MS_FUZZ_ENTRY(target)                                                                           \
    int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);                                       \
    int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)                                        \
    {                                                                                                   \
        (void)target(data, size);                                                                       \
        return 0;                                                                                       \
    }
#else
#define MS_FUZZ_ENTRY(target)
#endif

int ms_fuzz_veh(const uint8_t *data, size_t size);
int ms_fuzz_tir(const uint8_t *data, size_t size);
int ms_fuzz_cfg(const uint8_t *data, size_t size);
int ms_fuzz_ckpt(const uint8_t *data, size_t size);
int ms_fuzz_nodecfg(const uint8_t *data, size_t size);
int ms_fuzz_nsga2ckpt(const uint8_t *data, size_t size);
int ms_fuzz_frontchecks(const uint8_t *data, size_t size);
int ms_fuzz_sweepruns(const uint8_t *data, size_t size);
int ms_fuzz_sweepcsv(const uint8_t *data, size_t size);

#endif
