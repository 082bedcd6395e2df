/* steersim - desktop simulator: runs one maneuver on the vehicle model.
 *
 * The subcommands live in their own files (steersim_turn.c, steersim_dlc.c);
 * this file only dispatches.
 */
#include <stdio.h>
#include <string.h>

#include "ms_textfile.h"
#include "steersim.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: steersim COMMAND [options]\n"
            "commands:\n"
            "  turn   low-speed steady turn (METHOD.md section 3)\n"
            "  dlc    NATO double lane change (METHOD.md section 5)\n"
            "  slc    single lane change (first half of eq. 5.1)\n"
            "run 'steersim COMMAND --help' for the options of a command\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    char err[600];
    if (ms_text_args_ok(argc, argv, err, sizeof err) != 0) {
        fprintf(stderr, "steersim: %s\n", err);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "turn"))
        return steersim_turn_main(argc - 1, argv + 1);
    if (!strcmp(argv[1], "dlc"))
        return steersim_dlc_main(argc - 1, argv + 1, 0);
    if (!strcmp(argv[1], "slc"))
        return steersim_dlc_main(argc - 1, argv + 1, 1);
    fprintf(stderr, "steersim: unknown command '%s' (allowed: turn, dlc, slc)\n", argv[1]);
    return 2;
}
