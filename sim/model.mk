# sim/: steady-turn maneuver, circle fits, trace recorder, parameter files.
