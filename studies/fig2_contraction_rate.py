#!/usr/bin/python3
"""The paper's Fig. 2: packing fraction of 5000 equal spheres in a periodic box against the
contraction rate delta (Gan, Kamlah & Reimann 2010), several samples per delta.

Runs one `pebblepack sweep` of examples/fig2_periodic_mono.toml over delta = 1e-5 ... 1e-3 into
WORK (rerunning resumes: finished runs are kept), then copies its table to OUT/fig2.csv (one row
per run), writes OUT/fig2_summary.csv (mean, standard deviation and standard error of phi per
delta, from the sweep's sweep.json) and OUT/fig2.png (phi against delta, log axis, error bars =
standard deviation of the samples), and prints the summary.

    studies/fig2_contraction_rate.py [--pebblepack build/pebblepack] [--out docs/validation/fig2]
                                     [--work out/fig2/sweep] [--samples 4] [--threads 2]
                                     [--deltas 1e-5,2e-5,...]
"""
import argparse
import csv
import json
import pathlib
import shutil
import sys

from sweep_study import pyplot, run_sweep, write_summary_csv

ROOT = pathlib.Path(__file__).resolve().parent.parent
CONFIG = ROOT / "examples" / "fig2_periodic_mono.toml"
DELTAS = "1e-5,2e-5,5e-5,1e-4,2e-4,5e-4,1e-3"
KEY = "jodrey_tory.contraction_rate"
# What the paper says of its Fig. 2 (the figure itself is a plot): phi between these over
# delta = 1e-5 ... 1e-3, rising as delta falls; Jodrey & Tory's N = 1000 fit at slow rates.
PAPER_RANGE = (0.625, 0.645)
JODREY_TORY_SLOW = (0.642, 0.649)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pebblepack", default=ROOT / "build" / "pebblepack", type=pathlib.Path)
    parser.add_argument("--out", default=ROOT / "docs" / "validation" / "fig2", type=pathlib.Path)
    parser.add_argument("--work", default=pathlib.Path("out/fig2/sweep"), type=pathlib.Path)
    parser.add_argument("--samples", default=4, type=int)
    parser.add_argument("--threads", default=None, type=int)
    parser.add_argument("--deltas", default=DELTAS)
    args = parser.parse_args()

    run_sweep(args.pebblepack, CONFIG, [(KEY, args.deltas.split(","))], args.samples, args.work,
              args.threads)

    args.out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(args.work / "sweep.csv", args.out / "fig2.csv")
    sweep = json.loads((args.work / "sweep.json").read_text())
    points = []
    for p in sweep["points"]:
        points.append({"delta": float(p["values"][KEY]), "samples": p["samples"],
                       "phi_mean": p.get("phi_mean", float("nan")),
                       "phi_std": p.get("phi_std", float("nan")),
                       "phi_sem": p.get("phi_sem", float("nan"))})
    points.sort(key=lambda p: p["delta"])
    write_summary_csv(args.out / "fig2_summary.csv", points)
    with open(args.work / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for p in points:
        runs = [r for r in rows if float(r[KEY]) == p["delta"] and r["iterations"]]
        iterations = sum(int(r["iterations"]) for r in runs) / max(1, len(runs))
        seconds = sum(float(r["seconds"]) for r in runs) / max(1, len(runs))
        print(f"delta {p['delta']:7.0e}  phi {p['phi_mean']:.4f} +- {p['phi_sem']:.4f}"
              f" (sd {p['phi_std']:.4f}, {p['samples']} samples)"
              f"  {iterations / 1e6:6.2f} M iterations  {seconds:6.1f} s per run")

    plt = pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.axhspan(*JODREY_TORY_SLOW, color="tab:orange", alpha=0.15,
               label="Jodrey & Tory, slow rates (0.642-0.649)")
    for y in PAPER_RANGE:
        ax.axhline(y, color="k", linestyle="--", linewidth=0.8)
    ax.plot([], [], "k--", linewidth=0.8, label="Gan et al. 2010: range 0.625-0.645")
    ax.errorbar([p["delta"] for p in points], [p["phi_mean"] for p in points],
                yerr=[p["phi_std"] for p in points], marker="o", capsize=3,
                label=f"pebblepack, mean $\\pm$ sd of {args.samples} samples")
    ax.set_xscale("log")
    ax.set_xlabel(r"contraction rate $\delta$")
    ax.set_ylabel(r"packing factor $\phi$")
    ax.set_title("Equal spheres, N = 5000, periodic box")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "fig2.png", dpi=150)
    print(f"wrote {args.out / 'fig2.csv'}, {args.out / 'fig2_summary.csv'}, "
          f"{args.out / 'fig2.png'}")


if __name__ == "__main__":
    main()
