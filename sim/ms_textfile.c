/* ms_textfile.c - see ms_textfile.h. */
#include "ms_textfile.h"

#include "ms_atomic_file.h"   /* ms_file_kind */

#include <ctype.h>
#include <stdarg.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

char *ms_read_text_file(const char *path, char *err, size_t errlen)
{
    return ms_read_text_file_max(path, MS_TEXT_MAX_BYTES, err, errlen);
}

char *ms_read_text_file_max(const char *path, size_t max_bytes, char *err, size_t errlen)
{
    char vis[512];
    ms_text_visible(path ? path : "", vis, sizeof vis);
    /* stat first: a FIFO or a device is refused without being opened (opening a
     * FIFO blocks until a writer comes, reading /dev/zero never ends) */
    struct stat st;
    if (!path || stat(path, &st) != 0) {
        snprintf(err, errlen, "%s: cannot open: %s", vis, strerror(path ? errno : EINVAL));
        return NULL;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: %s, not a regular file (allowed: a regular file)", vis, ms_file_kind(st.st_mode));
        return NULL;
    }
    /* O_NONBLOCK: should the path be swapped for a FIFO after the stat, the open
     * still returns at once and the fstat below refuses it */
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot open: %s", vis, strerror(errno));
        return NULL;
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: %s, not a regular file (allowed: a regular file)", vis, ms_file_kind(st.st_mode));
        close(fd);
        return NULL;
    }
    if ((unsigned long long)st.st_size > (unsigned long long)max_bytes) {
        snprintf(err, errlen, "%s: %lld bytes, too large (allowed: at most %zu bytes)", vis,
                 (long long)st.st_size, max_bytes);
        close(fd);
        return NULL;
    }
    /* read to the end, at most one byte beyond the limit (the file may grow) */
    size_t cap = (size_t)st.st_size + 1u, n = 0;
    char *buf = malloc(cap + 1u);
    int bad = buf == NULL;
    while (!bad) {
        if (n == cap) {
            if (cap > max_bytes)
                break;
            cap = max_bytes + 1u;
            char *b2 = realloc(buf, cap + 1u);
            if (!b2) {
                bad = 1;
                break;
            }
            buf = b2;
        }
        const ssize_t got = read(fd, buf + n, cap - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            bad = 2;
            break;
        }
        if (got == 0)
            break;
        n += (size_t)got;
    }
    const int e = errno;
    close(fd);
    if (bad || n > max_bytes) {
        free(buf);
        if (bad == 1)
            snprintf(err, errlen, "%s: out of memory", vis);
        else if (bad == 2)
            snprintf(err, errlen, "%s: read error: %s", vis, strerror(e));
        else
            snprintf(err, errlen, "%s: too large (allowed: at most %zu bytes)", vis, max_bytes);
        return NULL;
    }
    buf[n] = '\0';
    if (ms_text_check_bytes(buf, n, vis, err, errlen) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

int ms_text_check_bytes(const char *text, size_t n, const char *name, char *err, size_t errlen)
{
    unsigned line = 1, col = 0;
    for (size_t i = 0; i < n; i++) {
        const unsigned char c = (unsigned char)text[i];
        col++;
        if (c == '\n') {
            line++;
            col = 0;
            continue;
        }
        if (c == '\t' || (c == '\r' && i + 1 < n && text[i + 1] == '\n'))
            continue;
        if (c == 0) {
            snprintf(err, errlen, "%s:%u:%u: NUL byte (not a text file)", name, line, col);
            return -1;
        }
        if (c < 0x20 || c == 0x7f) {
            snprintf(err, errlen, "%s:%u:%u: control byte 0x%02x (allowed: text, TAB and line ends)", name, line,
                     col, c);
            return -1;
        }
        if (c == 0xc2 && i + 1 < n && (unsigned char)text[i + 1] >= 0x80 && (unsigned char)text[i + 1] <= 0x9f) {
            snprintf(err, errlen, "%s:%u:%u: C1 control character U+%04X (allowed: text, TAB and line ends)", name,
                     line, col, (unsigned char)text[i + 1]);
            return -1;
        }
    }
    return 0;
}

int ms_text_next_line(const char **pos, char *line, size_t cap)
{
    const char *p = *pos;
    if (!*p)
        return 0;
    const char *nl = strchr(p, '\n');
    const size_t len = nl ? (size_t)(nl - p) : strlen(p);
    *pos = p + len + (nl ? 1 : 0);
    if (len >= cap)
        return -1;
    memcpy(line, p, len);
    line[len] = '\0';
    return 1;
}

char *ms_text_trim(char *s)
{
    while (*s && isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

/* The length of the decimal number at the start of s[0..n) if it spans all n
 * bytes, else 0. */
static size_t decimal_span(const char *s, size_t n)
{
    size_t i = 0, digits = 0;
    if (i < n && (s[i] == '+' || s[i] == '-'))
        i++;
    while (i < n && s[i] >= '0' && s[i] <= '9') {
        i++;
        digits++;
    }
    if (i < n && s[i] == '.') {
        i++;
        while (i < n && s[i] >= '0' && s[i] <= '9') {
            i++;
            digits++;
        }
    }
    if (digits == 0)
        return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-'))
            i++;
        size_t ed = 0;
        while (i < n && s[i] >= '0' && s[i] <= '9') {
            i++;
            ed++;
        }
        if (ed == 0)
            return 0;
    }
    return i == n ? n : 0;
}

/* s[0..n) (followed by a byte that ends a number for strtod) as a number. */
static int number_span(const char *s, size_t n, double *v)
{
    if (n == 0 || decimal_span(s, n) != n)
        return -1;
    char *end = NULL;
    errno = 0;
    const double d = strtod(s, &end);
    if (end != s + n || errno == ERANGE || !isfinite(d))
        return -1;
    *v = d;
    return 0;
}

int ms_text_number(const char *s, double *v)
{
    return s ? number_span(s, strlen(s), v) : -1;
}

int ms_text_uint(const char *s, uint64_t lo, uint64_t hi, uint64_t *v)
{
    if (!s || !*s)
        return -1;
    uint64_t x = 0;
    for (const char *p = s; *p; p++) {
        if (*p < '0' || *p > '9')
            return -1;
        const unsigned d = (unsigned)(*p - '0');
        if (x > (UINT64_MAX - d) / 10u)
            return -1;
        x = x * 10u + d;
    }
    if (x < lo || x > hi)
        return -1;
    *v = x;
    return 0;
}

int ms_text_numbers(const char *s, double *v, int max)
{
    if (!s)
        return -1;
    int n = 0;
    const char *p = s;
    for (;;) {
        const char *e = strchr(p, ',');
        const char *stop = e ? e : p + strlen(p);
        const char *a = p, *b = stop;
        while (a < b && (*a == ' ' || *a == '\t'))
            a++;
        while (b > a && (b[-1] == ' ' || b[-1] == '\t'))
            b--;
        if (n == max)
            return -1;
        /* strtod stops at the blank, comma or end after the item: the span test holds */
        if (number_span(a, (size_t)(b - a), &v[n]) != 0)
            return -1;
        n++;
        if (!e)
            return n;
        p = e + 1;
    }
}

int ms_text_has_control(const char *s)
{
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if (*p < 0x20 || *p == 0x7f || (*p == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f))
            return 1;
    return 0;
}

int ms_text_args_ok(int argc, char **argv, char *err, size_t errlen)
{
    for (int i = 1; i < argc; i++)
        if (ms_text_has_control(argv[i])) {
            char vis[400];
            snprintf(err, errlen, "argument %d '%s' holds a control byte (not allowed in arguments)", i,
                     ms_text_visible(argv[i], vis, sizeof vis));
            return -1;
        }
    return 0;
}

const char *ms_text_visible(const char *s, char *buf, size_t cap)
{
    if (cap == 0)
        return buf;
    size_t o = 0;
    const size_t room = cap > 4 ? cap - 4 : 0;   /* keep space for "..." and the NUL */
    int cut = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        char tmp[12];
        size_t k;
        if (*p < 0x20 || *p == 0x7f) {
            k = (size_t)snprintf(tmp, sizeof tmp, "\\x%02x", *p);
        } else if (*p == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f) {
            k = (size_t)snprintf(tmp, sizeof tmp, "\\xc2\\x%02x", p[1]);
            p++;
        } else {
            tmp[0] = (char)*p;
            k = 1;
        }
        if (o + k > room) {
            cut = 1;
            break;
        }
        memcpy(buf + o, tmp, k);
        o += k;
    }
    if (cut && cap > 4) {
        memcpy(buf + o, "...", 3);
        o += 3;
    }
    buf[o < cap ? o : cap - 1] = '\0';
    return buf;
}

int ms_text_key_value(char *s, char **key, char **value)
{
    char *eq = strchr(s, '=');
    if (!eq)
        return -1;
    *eq = '\0';
    *key = ms_text_trim(s);
    *value = ms_text_trim(eq + 1);
    return 0;
}

/* ---- keys seen ------------------------------------------------------------ */

struct ms_text_key_ {
    char *name;        /* section '\n' key, case-folded when fold_case; NULL: free slot */
    uint64_t hash;
    unsigned line;
};

void ms_text_keys_init(ms_text_keys *k, bool fold_case)
{
    k->slot = NULL;
    k->cap = k->n = 0;
    k->fold_case = fold_case;
}

void ms_text_keys_free(ms_text_keys *k)
{
    for (size_t i = 0; i < k->cap; i++)
        free(k->slot[i].name);
    free(k->slot);
    k->slot = NULL;
    k->cap = k->n = 0;
}

static uint64_t fnv1a(const char *s)
{
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 1099511628211ull;
    }
    return h;
}

/* Insert without growing (cap > n); the slot of name. */
static struct ms_text_key_ *probe(struct ms_text_key_ *slot, size_t cap, const char *name, uint64_t h)
{
    size_t i = (size_t)(h & (cap - 1u));
    while (slot[i].name && (slot[i].hash != h || strcmp(slot[i].name, name)))
        i = (i + 1u) & (cap - 1u);
    return &slot[i];
}

int ms_text_keys_add(ms_text_keys *k, const char *section, const char *key, unsigned line, unsigned *first_line)
{
    const size_t ls = strlen(section), lk = strlen(key);
    char *name = malloc(ls + lk + 2u);
    if (!name)
        return -1;
    memcpy(name, section, ls);
    name[ls] = '\n';
    memcpy(name + ls + 1, key, lk + 1);
    if (k->fold_case)
        for (char *c = name; *c; c++)
            *c = (char)tolower((unsigned char)*c);
    const uint64_t h = fnv1a(name);
    if (k->cap) {
        struct ms_text_key_ *s = probe(k->slot, k->cap, name, h);
        if (s->name) {
            if (first_line)
                *first_line = s->line;
            free(name);
            return 1;
        }
    }
    if (2u * (k->n + 1u) > k->cap) {
        const size_t nc = k->cap ? 2u * k->cap : 64u;
        struct ms_text_key_ *ns = calloc(nc, sizeof *ns);
        if (!ns) {
            free(name);
            return -1;
        }
        for (size_t i = 0; i < k->cap; i++)
            if (k->slot[i].name)
                *probe(ns, nc, k->slot[i].name, k->slot[i].hash) = k->slot[i];
        free(k->slot);
        k->slot = ns;
        k->cap = nc;
    }
    struct ms_text_key_ *s = probe(k->slot, k->cap, name, h);
    s->name = name;
    s->hash = h;
    s->line = line;
    k->n++;
    return 0;
}

int ms_text_errf(char *err, size_t len, const char *fmt, ...)
{
    if (err && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, len, fmt, ap);
        va_end(ap);
    }
    return -1;
}
