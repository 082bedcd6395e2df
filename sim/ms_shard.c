/* ms_shard.c - shard specifications and the file hash of the merge check (see ms_shard.h). */
#include "ms_shard.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "ms_ckpt.h"
#include "ms_textfile.h"

/* A decimal 1..MS_SHARD_MAX from s up to the first non-digit; the rest in *end. */
static int parse_count(const char *s, const char **end, uint32_t *v)
{
    uint32_t x = 0;
    const char *p = s;
    while (*p >= '0' && *p <= '9') {
        x = x * 10u + (uint32_t)(*p - '0');
        if (x > MS_SHARD_MAX)
            return -1;
        p++;
    }
    if (p == s || x < 1u || (*s == '0'))
        return -1;
    *end = p;
    *v = x;
    return 0;
}

int ms_shard_parse(const char *text, ms_shard *s)
{
    const char *p;
    uint32_t i, n;
    if (!text || parse_count(text, &p, &i) || *p != '/' || parse_count(p + 1, &p, &n) || *p || i > n)
        return -1;
    s->index = i;
    s->count = n;
    return 0;
}

int ms_file_fnv1a64(const char *path, uint64_t *hash, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return ms_text_errf(err, errlen, "%s: %s", path, strerror(errno));
    uint64_t h = MS_CKPT_FNV_START;
    unsigned char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        h = ms_ckpt_fnv1a(h, buf, n);
    const int bad = ferror(f);
    fclose(f);
    if (bad)
        return ms_text_errf(err, errlen, "%s: read error", path);
    *hash = h;
    return 0;
}
