/* PLACEHOLDER until issue 3 lands: owned by the vehicle-model work. */
#include <stdio.h>
#include "steersim.h"
int steersim_turn_main(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "steersim turn: not implemented yet\n");
    return 2;
}
