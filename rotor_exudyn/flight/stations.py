"""Output stations: the radial stations of the UH-60A flight-test strain gauges used by the seed
paper's figures (flap, chord and torsion moments at 11.3 % R to 90 % R)."""

DEFAULT_STATIONS_R_OVER_R = (0.113, 0.20, 0.30, 0.40, 0.50, 0.60, 0.70, 0.80, 0.90)
