# core/: the vehicle models (nonlinear, bicycle, PAC2002 tire, reference 8x8).
# Sources are added here as they land (a missing file would break every build).
