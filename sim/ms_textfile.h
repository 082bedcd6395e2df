/* ms_textfile.h - the file-input policy every reader shares (ms_tirfile.c,
 * ms_vehfile.c, ms_cfgfile.c, ms_ckpt.c, ms_nodecfg.c) and the one number
 * grammar of every file and option (docs/DEVELOPING.md, "Input policy"):
 *
 *   - a reader opens a regular file only: a FIFO, a device, a socket or a
 *     directory is refused at once (opened non-blocking, never read), with a
 *     message naming the path and what it is;
 *   - at most MS_TEXT_MAX_BYTES bytes (a checkpoint: MS_CKPT_MAX_BYTES); a file
 *     of exactly that size is read;
 *   - bytes checked: no NUL and no other control character than TAB, and CR
 *     only in a CR LF line end (an escape sequence can never reach a message);
 *   - a line too long for its reader is an error, never split or cut;
 *   - numbers are decimal only ([+-]digits[.digits][e[+-]digits]; no hex, no
 *     inf or nan, no overflow), then checked against the field's range by the
 *     reader, whose message gives the range;
 *   - a key given twice is an error (ms_text_keys);
 *   - text echoed in a message goes through ms_text_visible (control bytes as \xNN).
 */
#ifndef MS_TEXTFILE_H
#define MS_TEXTFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define MS_TEXT_MAX_BYTES (4u << 20)   /* 4 MiB: the largest parameter file any reader takes */

/* Read a whole text file under the policy above into a NUL-terminated malloc'd
 * buffer (caller frees); NULL with "path: why" (path made visible) in err. */
char *ms_read_text_file(const char *path, char *err, size_t errlen);

/* The same with a reader's own size limit (checkpoints: ms_ckpt.h). */
char *ms_read_text_file_max(const char *path, size_t max_bytes, char *err, size_t errlen);

/* Check n bytes of text against the byte policy (no NUL, no control byte but
 * TAB and CR LF); 0, or -1 with "name:line:column: why" in err. */
int ms_text_check_bytes(const char *text, size_t n, const char *name, char *err, size_t errlen);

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

/* Parse s as one decimal number (the grammar above, nothing before or after
 * it, finite, no overflow or underflow) into *v; 0, or -1 (*v untouched). */
int ms_text_number(const char *s, double *v);

/* Parse s as an unsigned decimal integer (digits only) in lo..hi into *v; 0, or -1. */
int ms_text_uint(const char *s, uint64_t lo, uint64_t hi, uint64_t *v);

/* Parse s as a comma-separated list of numbers (ms_text_number each, no empty
 * item) into v[max]: the count, or -1 when an item is not a number or there
 * are more than max (nothing is cut). */
int ms_text_numbers(const char *s, double *v, int max);

/* 1 when s holds a control byte (C0 including TAB, DEL, or a C1 control in
 * UTF-8), else 0: the command-line layer refuses such arguments. */
int ms_text_has_control(const char *s);

/* Every program's first check: no argument may hold a control byte (an
 * escape sequence would reach the terminal through every message that echoes
 * it).  0, or -1 with "argument N 'VISIBLE' holds a control byte ..." in err. */
int ms_text_args_ok(int argc, char **argv, char *err, size_t errlen);

/* s with every control byte (C0, DEL, and the C1 controls in UTF-8) written
 * as \xNN, into buf[cap]; a copy that does not fit ends in "..." (the message
 * says it is cut).  Returns buf.  For echoing names and values in messages. */
const char *ms_text_visible(const char *s, char *buf, size_t cap);

/* The keys seen so far in one file, for "given twice" (first line named).
 * Keys compare case-insensitively when fold_case, within their section. */
typedef struct {
    struct ms_text_key_ *slot;
    size_t cap, n;
    bool fold_case;
} ms_text_keys;

/* An empty set. */
void ms_text_keys_init(ms_text_keys *k, bool fold_case);

/* Record section/key (section may be "") seen on line: 0 when new, 1 when
 * already seen (*first_line: where), -1 out of memory. */
int ms_text_keys_add(ms_text_keys *k, const char *section, const char *key, unsigned line,
                     unsigned *first_line);

/* Free the set (safe on an initialised, empty one). */
void ms_text_keys_free(ms_text_keys *k);

#endif
