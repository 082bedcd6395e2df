/* steersim.h - subcommands of build/steersim. */
#ifndef STEERSIM_H
#define STEERSIM_H

/* `steersim turn ...`: argv[0] is "turn".  Returns the process exit status. */
int steersim_turn_main(int argc, char **argv);

/* `steersim dlc|slc ...`: argv[0] is the command; single = 1 for the single lane change. */
int steersim_dlc_main(int argc, char **argv, int single);

#endif
