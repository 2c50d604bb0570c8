#!/usr/bin/env python3
"""Writes data/outdoor_terrains_synthetic.csv: a SYNTHETIC stand-in for the outdoor dataset of
the paper's Sec. 5.3 / Table 5 (the real Prokop Valley recordings are not public).

Deterministic (random.Random(42), Python standard library only):
    python3 data/generate_outdoor_terrains.py > data/outdoor_terrains_synthetic.csv

Per terrain: 5 probing spots x 12 bumper samples. A spot's A^hist descriptor is the normalised
8-bin prototype histogram (white, black, grey, blue, green, red, brown, magenta) of the 29 cells
within r_hist = 0.15 m, each cell drawn from the terrain's colour mix; the samples at one spot see
the same disc, except that with probability 0.15 one cell's colour flickers to another draw
(camera noise). Forces are normal around Table 5's ground truth (1.1, 2.5, 13.9, 12.3 N)."""
import random

BINS = ["white", "black", "grey", "blue", "green", "red", "brown", "magenta"]
TERRAINS = [
    # name, colour mix over BINS, force mean [N], force stddev [N]
    ("sparse_grass", [0.05, 0.05, 0.15, 0.00, 0.45, 0.00, 0.30, 0.00], 1.100, 0.010),
    ("dense_grass", [0.10, 0.02, 0.25, 0.00, 0.60, 0.00, 0.03, 0.00], 2.546, 0.377),
    ("tree_trunk", [0.00, 0.25, 0.15, 0.00, 0.05, 0.00, 0.55, 0.00], 13.869, 0.282),
    ("rock", [0.20, 0.15, 0.60, 0.00, 0.00, 0.00, 0.05, 0.00], 12.308, 0.480),
]
CELLS = 29
SPOTS = 5
SAMPLES_PER_SPOT = 12


def main():
    rng = random.Random(42)
    print("terrain,force," + ",".join("f%d" % (i + 1) for i in range(len(BINS))))
    for name, mix, mean, std in TERRAINS:
        for _ in range(SPOTS):
            disc = rng.choices(range(len(BINS)), weights=mix, k=CELLS)
            for _ in range(SAMPLES_PER_SPOT):
                cells = list(disc)
                if rng.random() < 0.15:
                    cells[rng.randrange(CELLS)] = rng.choices(range(len(BINS)), weights=mix)[0]
                hist = [cells.count(b) / CELLS for b in range(len(BINS))]
                force = max(0.0, rng.gauss(mean, std))
                print("%s,%.4f,%s" % (name, force, ",".join("%.6f" % h for h in hist)))


if __name__ == "__main__":
    main()
