#!/usr/bin/python3
"""Structure of the paper's X-ray tomography cylinder (Gan, Kamlah & Reimann 2010, section 5):
radial and axial packing-factor profiles, coordination numbers, cross-sections.

Packs examples/xray_cylinder.toml (the main job: 8421 pebbles of 2.3 mm, D = 48.9 mm,
H = 46.3 mm, phi = 0.617 at delta = 3.5e-4) for each seed with `pebblepack pack`, which analyses
the packing and draws its figures, then copies the figures of the first seed and the profiles
and coordination histograms of all seeds into OUT, and prints the figures compared in
docs/validation.md:
- the depth of the layered wall zone: the distance from the side wall (in d) beyond which the
  radial profile, averaged over the seeds, stays within bulk +- 0.03 (and +- 0.015) for 2 d, where bulk is its
  mean beyond 6 d from the wall;
- the coordination numbers of interior spheres: range, mode and mean per seed.

    studies/xray_structure.py [--pebblepack build/pebblepack] [--out docs/validation/xray_cylinder]
                              [--seeds 3]
"""
import argparse
import csv
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
FIGURES = ["profile_radial", "profile_axial", "profile_wall_distance", "coordination_histogram",
           "section_1", "section_2", "projection_r_theta", "projection_r_z", "pair_correlation"]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def wall_zone_depth(profiles, diameter, radius, band=0.03, bulk_from=6.0, settle=2.0):
    """The distance (R - r)/d from the wall beyond which the seed-averaged radial profile stays
    within bulk +- band for at least `settle` diameters (near the axis the bins are small and
    noisy, so "the last excursion" would measure noise)."""
    rows = len(profiles[0])
    distance = [(radius - float(profiles[0][i]["centre"])) / diameter for i in range(rows)]
    phi = [sum(float(p[i]["packing_fraction"]) for p in profiles) / len(profiles)
           for i in range(rows)]
    bulk_values = [f for x, f in zip(distance, phi) if x >= bulk_from]
    bulk = sum(bulk_values) / len(bulk_values)
    for x in sorted(distance):  # from the wall inwards
        window = [f for y, f in zip(distance, phi) if x <= y <= x + settle]
        if all(abs(f - bulk) <= band for f in window):
            return x, bulk
    return distance[-1], bulk


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pebblepack", default=str(ROOT / "build" / "pebblepack"))
    parser.add_argument("--out", default=str(ROOT / "docs" / "validation" / "xray_cylinder"))
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    config = ROOT / "examples" / "xray_cylinder.toml"
    profiles, rows = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(1, args.seeds + 1):
            run = pathlib.Path(tmp) / f"seed{seed}"
            subprocess.run([args.pebblepack, "pack", str(config), "-o", str(run), "-q",
                            "--set", f"jodrey_tory.seed={seed}",
                            "--set", f"analysis.figures={'true' if seed == 1 else 'false'}"],
                           check=True)
            analysis = json.load(open(run / "analysis" / "analysis.json"))
            profiles.append(read_rows(run / "analysis" / "profile_radial.csv"))
            histogram = read_rows(run / "analysis" / "coordination_histogram.csv")
            present = [int(r["contacts"]) for r in histogram if int(r["spheres"]) > 0]
            mode = max(histogram, key=lambda r: int(r["spheres"]))["contacts"]
            rows.append((seed, min(present), max(present), int(mode),
                         analysis["coordination"]["mean"], analysis["packing_fraction"]))
            for name in ["profile_radial.csv", "profile_axial.csv", "coordination_histogram.csv"]:
                shutil.copy(run / "analysis" / name, out / f"seed{seed}_{name}")
            if seed == 1:
                for figure in FIGURES:
                    shutil.copy(run / "analysis" / "figures" / f"{figure}.png", out)
                container = analysis["container"]
                diameter = analysis["mean_diameter"]
    for band in (0.03, 0.015):
        depth, bulk = wall_zone_depth(profiles, diameter, container["radius"], band=band)
        print(f"layered wall zone: beyond {depth:.2f} d from the wall the radial profile stays "
              f"within bulk {bulk:.4f} +- {band} (mean of {args.seeds} seeds)")
    print("seed  n_C range  mode  mean   phi")
    for seed, low, high, mode, mean, phi in rows:
        print(f"{seed:4d}  {low:2d}-{high:<2d}      {mode:4d}  {mean:.3f}  {phi:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
