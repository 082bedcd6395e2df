/* ms_dbcgen - print data/multisteer.dbc from the protocol table in core/ms_proto.c. */
#include <stdio.h>
#include <string.h>

#include "ms_dbc.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: ms_dbcgen [-o FILE]\n"
               "Print the multisteer CAN protocol (core/ms_proto.c) as a DBC file:\n"
               "to stdout, or to FILE (written to FILE.tmp, then renamed).\n");
}

int main(int argc, char **argv)
{
    const char *out = NULL;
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
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", out) >= (int)sizeof tmp) {
        fprintf(stderr, "ms_dbcgen: output path too long\n");
        return 2;
    }
    FILE *f = fopen(tmp, "w");
    if (!f) {
        perror(tmp);
        return 1;
    }
    int rc = ms_dbc_write(f);
    if (fclose(f) != 0 || rc != 0 || rename(tmp, out) != 0) {
        perror(out);
        remove(tmp);
        return 1;
    }
    return 0;
}
