/* ms_dbcgen - print data/multisteer.dbc from the protocol table in core/can/ms_proto.c. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "ms_atomic_file.h"
#include "ms_dbc.h"
#include "ms_textfile.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: ms_dbcgen [-o FILE]\n"
               "Print the multisteer CAN protocol (core/can/ms_proto.c) as a DBC file:\n"
               "to stdout, or to FILE (written to a temp file beside it, then renamed).\n");
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    char aerr[600];
    if (ms_text_args_ok(argc, argv, aerr, sizeof aerr) != 0) {
        fprintf(stderr, "ms_dbcgen: %s\n", aerr);
        return 2;
    }
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "-o") && i + 1 < argc) {
            out = argv[++i];
        } else {
            fprintf(stderr, "ms_dbcgen: unknown argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (!out)
        return ms_dbc_write(stdout) == 0 && fflush(stdout) == 0 ? 0 : 1;
    ms_atomic_file af;
    if (ms_atomic_open(&af, out) != 0) {
        const int e = errno;
        fprintf(stderr, "ms_dbcgen: %s: cannot create: %s\n", out, ms_atomic_strerror(e));
        return e == ENAMETOOLONG ? 2 : 1;
    }
    if (ms_dbc_write(af.f) != 0) {
        ms_atomic_abort(&af);
        fprintf(stderr, "ms_dbcgen: %s: write failed\n", out);
        return 1;
    }
    if (ms_atomic_commit(&af) != 0) {
        fprintf(stderr, "ms_dbcgen: %s: %s\n", out, ms_atomic_strerror(errno));
        return 1;
    }
    return 0;
}
