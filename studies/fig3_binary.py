#!/usr/bin/python3
"""The paper's Fig. 3: packing fraction of binary mixtures against the large-sphere volume
fraction phi_L, for size ratios r_L/r_S = 5/3, 3 and 7 (Gan, Kamlah & Reimann 2010).

Runs one `pebblepack sweep` of examples/fig3_periodic_binary.toml (N = 5000, periodic box,
delta = 1e-4) over the three size ratios (particles.diameters) and phi_L = 0.1 ... 0.9
(particles.volume_fractions) into WORK (rerunning resumes: finished runs are kept), then writes
OUT/fig3.csv (one row per run), OUT/fig3_summary.csv (mean, standard deviation and standard
error of phi per point, from the sweep's sweep.json) and OUT/fig3.png, and prints the summary.
Runs that cannot be made (too few large spheres for the periodic box at a wide ratio and small
phi_L) are recorded as failed in the table and left out of the plot.

    studies/fig3_binary.py [--pebblepack build/pebblepack] [--out docs/validation]
                           [--work out/fig3/sweep] [--samples 3] [--threads 2]
"""
import argparse
import csv
import json
import pathlib
import sys

from sweep_study import pyplot, run_sweep, write_summary_csv

ROOT = pathlib.Path(__file__).resolve().parent.parent
CONFIG = ROOT / "examples" / "fig3_periodic_binary.toml"
# Small spheres of 1 mm; the large ones r_L / r_S times larger: (label, ratio, TOML value).
RATIOS = [("5/3", 5.0 / 3.0), ("3", 3.0), ("7", 7.0)]
LARGE_FRACTIONS = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
DIAMETERS_KEY = "particles.diameters"
FRACTIONS_KEY = "particles.volume_fractions"
# The paper's values quoted in its text (Fig. 3 itself is a plot): (ratio label, phi_L, phi).
PAPER = [("5/3", 0.7, 0.6606), ("3", 0.7, 0.7123)]


def diameters_value(ratio):
    return f"[{1e-3 * ratio!r},0.001]"


def fractions_value(phi_large):
    return f"[{phi_large!r},{round(1.0 - phi_large, 12)!r}]"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pebblepack", default=ROOT / "build" / "pebblepack", type=pathlib.Path)
    parser.add_argument("--out", default=ROOT / "docs" / "validation", type=pathlib.Path)
    parser.add_argument("--work", default=pathlib.Path("out/fig3/sweep"), type=pathlib.Path)
    parser.add_argument("--samples", default=3, type=int)
    parser.add_argument("--threads", default=None, type=int)
    args = parser.parse_args()

    label_of = {diameters_value(ratio): label for label, ratio in RATIOS}
    phi_large_of = {fractions_value(p): p for p in LARGE_FRACTIONS}
    run_sweep(args.pebblepack, CONFIG, [(DIAMETERS_KEY, list(label_of)),
                                        (FRACTIONS_KEY, list(phi_large_of))],
              args.samples, args.work, args.threads)

    with open(args.work / "sweep.csv", newline="") as f:
        runs = list(csv.DictReader(f))
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "fig3.csv", "w", newline="") as f:
        fields = ["ratio", "phi_large", "sample", "seed", "N", "phi", "iterations", "seconds",
                  "status", "message"]
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        for r in runs:
            writer.writerow({"ratio": label_of[r[DIAMETERS_KEY]],
                             "phi_large": phi_large_of[r[FRACTIONS_KEY]],
                             **{k: r[k] for k in fields[2:]}})

    sweep = json.loads((args.work / "sweep.json").read_text())
    order = {label: k for k, (label, _) in enumerate(RATIOS)}
    points = []
    for p in sweep["points"]:
        if "phi_mean" not in p:
            continue  # no packing at this point
        points.append({"ratio": label_of[p["values"][DIAMETERS_KEY]],
                       "phi_large": phi_large_of[p["values"][FRACTIONS_KEY]],
                       "samples": p["samples"], "phi_mean": p["phi_mean"],
                       "phi_std": p.get("phi_std", 0.0), "phi_sem": p.get("phi_sem", 0.0)})
    points.sort(key=lambda p: (order[p["ratio"]], p["phi_large"]))
    write_summary_csv(args.out / "fig3_summary.csv", points)
    for p in points:
        print(f"ratio {p['ratio']:>3}  phi_L {p['phi_large']:.1f}  phi {p['phi_mean']:.4f}"
              f" +- {p['phi_sem']:.4f} (sd {p['phi_std']:.4f}, {p['samples']} samples)")

    plt = pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for (label, _), marker in zip(RATIOS, "osD"):
        mine = [p for p in points if p["ratio"] == label]
        ax.errorbar([p["phi_large"] for p in mine], [p["phi_mean"] for p in mine],
                    yerr=[p["phi_std"] for p in mine], marker=marker, capsize=3,
                    label=f"pebblepack, $r_L/r_S$ = {label}")
    ax.plot([p[1] for p in PAPER], [p[2] for p in PAPER], "k*", markersize=11,
            label="Gan et al. 2010 (quoted values)")
    ax.set_xlabel(r"volume fraction of large spheres $\phi_L$")
    ax.set_ylabel(r"packing factor $\phi$")
    ax.set_title(r"Binary mixtures, N = 5000, $\delta$ = 1e-4, periodic box")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "fig3.png", dpi=150)
    print(f"wrote {args.out / 'fig3.csv'}, {args.out / 'fig3_summary.csv'}, "
          f"{args.out / 'fig3.png'}")


if __name__ == "__main__":
    main()
