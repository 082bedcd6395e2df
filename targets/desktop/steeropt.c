/* steeropt - the genetic-algorithm optimiser of the thesis (METHOD.md 4, 5, 6).
 *
 *   steeropt turn  [--run 1..6 | GA flags] [--bias B1] [--fitness biased|penalty]
 *   steeropt dlc   [--angles L1,..,R4 | --config original|FILE] [GA flags]
 *   steeropt calibrate [GA flags] [--polish N]
 *   steeropt sweep --b1 LIST [GA flags] [--shard I/N]
 *   steeropt strategies [--strategies LIST] [GA flags]
 *   steeropt front [NSGA-II flags] [--dlc-budget N] [--html FILE] [--shard I/N]
 *   steeropt axles [--angles L1,..,R4 | --config original|FILE] [GA flags] [--dlc-budget N] [--sens-points N]
 *   steeropt merge DIR1 .. DIRn --out DIR     (the shards of one front or sweep study)
 *   steeropt sphere [GA flags] [--eval-delay-us N]   (synthetic problem: tests, engine bench)
 *
 * Every run: progress per generation on stderr; key=value lines and a human
 * table on stdout; files in --out DIR (generations.csv, checkpoint.txt, fitness.svg,
 * the best individual's files).  --resume DIR continues from DIR/checkpoint.txt
 * bit-identically; Ctrl-C (SIGINT/SIGTERM) stops after the current generation
 * with a valid checkpoint.
 */
#include <stdio.h>

#include "steeropt.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: steeropt COMMAND [options]\n"
               "commands:\n"
               "  turn       optimise the 8 maximum angles for the steady turn (--run 1..6: Table 4.4)\n"
               "  dlc        tune the lane-change steering function for given maximum angles\n"
               "  calibrate  fit the reference vehicle's unknowns to METHOD.md 1.1 and 1.2\n"
               "  sweep      one turning optimisation per bias b1: trade-off + lane-change test\n"
               "  strategies compare the rear-axle steering strategies on the lane change and the turn\n"
               "  front      the whole radius/slip trade-off front (NSGA-II), every point in the lane change\n"
               "  axles      optimise the axle positions (and angles) for the turn; lane change, sensitivities\n"
               "  merge      join the shards of a front or sweep study (--shard I/N) into the one-run result\n"
               "  sphere     synthetic problem (tests, engine benchmark)\n"
               "run 'steeropt COMMAND --help' for the options of a command\n");
}

int main(int argc, char **argv)
{
    static const ms_cli_command cmds[] = {
        { "turn", cmd_turn }, { "dlc", cmd_dlc }, { "calibrate", cmd_calibrate },
        { "sweep", cmd_sweep }, { "strategies", cmd_strategies }, { "sphere", cmd_sphere },
        { "front", cmd_front }, { "merge", cmd_merge }, { "axles", cmd_axles },
    };
    return ms_cli_dispatch("steeropt", argc, argv, cmds, ARRAY_LEN(cmds), usage);
}
