/* ms_textfile.c - see ms_textfile.h. */
#include "ms_textfile.h"

#include <ctype.h>
#include <stdarg.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char *ms_read_text_file(const char *path, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 4u << 20, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        fclose(f);
        snprintf(err, errlen, "%s: out of memory", path);
        return NULL;
    }
    n = fread(buf, 1, cap, f);
    int bad = ferror(f);
    int more = !feof(f);
    fclose(f);
    if (bad || more) {
        free(buf);
        snprintf(err, errlen, "%s: %s", path, bad ? "read error" : "larger than 4 MiB");
        return NULL;
    }
    buf[n] = '\0';
    if (memchr(buf, '\0', n)) {
        free(buf);
        snprintf(err, errlen, "%s: not a text file (NUL byte)", path);
        return NULL;
    }
    return buf;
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

int ms_text_number(const char *s, double *v)
{
    char *end = NULL;
    errno = 0;
    const double d = strtod(s, &end);
    if (end == s || errno == ERANGE)
        return -1;
    while (isspace((unsigned char)*end))
        end++;
    if (*end)
        return -1;
    *v = d;
    return 0;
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
