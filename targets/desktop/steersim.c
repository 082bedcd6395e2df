/* steersim - desktop simulator: runs one maneuver on the vehicle model.
 *
 * The subcommands live in their own files (steersim_turn.c, steersim_dlc.c);
 * this file only dispatches.
 */
#include <stdio.h>

#include "ms_cli.h"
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

static int dlc_main(int argc, char **argv) { return steersim_dlc_main(argc, argv, 0); }
static int slc_main(int argc, char **argv) { return steersim_dlc_main(argc, argv, 1); }

int main(int argc, char **argv)
{
    static const ms_cli_command cmds[] = { { "turn", steersim_turn_main }, { "dlc", dlc_main }, { "slc", slc_main } };
    return ms_cli_dispatch("steersim", argc, argv, cmds, sizeof cmds / sizeof cmds[0], usage);
}
