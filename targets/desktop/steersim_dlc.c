/* PLACEHOLDER until issue 4 lands: owned by the maneuver work. */
#include <stdio.h>
#include "steersim.h"
int steersim_dlc_main(int argc, char **argv, int single)
{
    (void)argc; (void)argv; (void)single;
    fprintf(stderr, "steersim dlc: not implemented yet\n");
    return 2;
}
