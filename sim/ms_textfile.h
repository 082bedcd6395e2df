/* ms_textfile.h - the line-oriented text parsing the parameter-file readers share
 * (ms_tirfile.c, ms_vehfile.c, ms_cfgfile.c): whole-file read, line splitting,
 * trimming and "key = value" splitting.  Each reader keeps its own comment
 * rules, sections and keys. */
#ifndef MS_TEXTFILE_H
#define MS_TEXTFILE_H

#include <stddef.h>

/* Read a whole text file (at most 4 MiB, no NUL byte) into a NUL-terminated
 * malloc'd buffer (caller frees); NULL with "path: why" in err. */
char *ms_read_text_file(const char *path, char *err, size_t errlen);

/* Copy the next line of the text at *pos (without its '\n') into line[cap]
 * and advance *pos past it: 1, 0 at the end of the text, -1 when the line has
 * cap or more characters (*pos then still advances past it). */
int ms_text_next_line(const char **pos, char *line, size_t cap);

/* Strip leading and trailing white space in place; returns the start. */
char *ms_text_trim(char *s);

/* Split s at its first '=' into trimmed *key and *value (s is modified); 0, or -1 without '='. */
int ms_text_key_value(char *s, char **key, char **value);

/* printf into err[len] (nothing when err is NULL or len 0): the readers' and
 * parsers' error messages.  Returns -1, the failure value of their functions. */
int ms_text_errf(char *err, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Parse s as one number (strtod syntax, trailing white space allowed, no
 * overflow) into *v; 0, or -1 when it is not exactly a number. */
int ms_text_number(const char *s, double *v);

#endif
