#!/usr/bin/python3
"""The paper's Fig. 3: packing fraction of binary mixtures against the large-sphere volume
fraction phi_L, for size ratios r_L/r_S = 5/3, 3 and 7 (Gan, Kamlah & Reimann 2010).

N = 5000 spheres in a periodic box, delta = 1e-4, several seeds per point. Each run is one
`pebblepack pack` with its own config; finished runs are kept and skipped when the script is
run again. Writes OUT/fig3.csv (one row per run), OUT/fig3_summary.csv (mean, standard
deviation and standard error of phi per point) and, when matplotlib is installed, OUT/fig3.png.

    studies/fig3_binary.py [--pebblepack build/pebblepack] [--out out/fig3] [--seeds 3]
                           [--jobs 2] [--count 5000] [--delta 1e-4]
"""
import argparse
import concurrent.futures
import csv
import json
import math
import pathlib
import statistics
import subprocess
import sys

RATIOS = [("5/3", 5.0 / 3.0), ("3", 3.0), ("7", 7.0)]
LARGE_FRACTIONS = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
# The paper's values quoted in its text (Fig. 3 itself is a plot): (ratio label, phi_L, phi).
PAPER = [("5/3", 0.7, 0.6606), ("3", 0.7, 0.7123)]

CONFIG = """[container]
shape = "periodic_box"

[particles]
count = {count}
distribution = "binary"
diameters = [{d_large!r}, {d_small!r}]
volume_fractions = [{phi_large!r}, {phi_small!r}]

[jodrey_tory]
contraction_rate = {delta!r}
move_exponent = 1
seed = {seed}
"""


def run_one(pebblepack, out, count, delta, label, ratio, phi_large, seed):
    name = f"ratio{label.replace('/', '_')}_phiL{phi_large:.1f}_seed{seed}"
    run_dir = out / "runs" / name
    summary = run_dir / "summary.json"
    if not summary.exists():
        config = out / "configs" / f"{name}.toml"
        config.parent.mkdir(parents=True, exist_ok=True)
        # Small spheres of 1 mm; the large ones r_L / r_S times larger.
        config.write_text(CONFIG.format(count=count, d_large=1e-3 * ratio, d_small=1e-3,
                                        phi_large=phi_large, phi_small=round(1.0 - phi_large, 12),
                                        delta=delta, seed=seed))
        result = subprocess.run([str(pebblepack), "pack", str(config), "-o", str(run_dir), "-q",
                                 "--no-analysis"],
                                capture_output=True, text=True)
        if result.returncode != 0:
            # Recorded, not fatal: e.g. too few large spheres for the periodic box at low phi_L
            # and a wide ratio.
            return {"ratio": label, "phi_large": phi_large, "seed": seed, "N": count,
                    "phi": math.nan, "iterations": 0, "seconds": 0.0,
                    "status": result.stderr.strip().replace("\n", " ")}
    s = json.loads(summary.read_text())
    return {"ratio": label, "phi_large": phi_large, "seed": seed, "N": s["N"],
            "phi": s["packing_fraction"], "iterations": s["iterations"],
            "seconds": s["wall_seconds"], "status": s["status"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pebblepack", default="build/pebblepack", type=pathlib.Path)
    parser.add_argument("--out", default="out/fig3", type=pathlib.Path)
    parser.add_argument("--seeds", default=3, type=int)
    parser.add_argument("--jobs", default=2, type=int)
    parser.add_argument("--count", default=5000, type=int)
    parser.add_argument("--delta", default=1e-4, type=float)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    tasks = [(label, ratio, phi_large, seed) for label, ratio in RATIOS
             for phi_large in LARGE_FRACTIONS for seed in range(1, args.seeds + 1)]
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_one, args.pebblepack, args.out, args.count, args.delta, *t)
                   for t in tasks]
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            rows.append(future.result())
            print(f"\r{done}/{len(tasks)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    order = {label: k for k, (label, _) in enumerate(RATIOS)}
    rows.sort(key=lambda r: (order[r["ratio"]], r["phi_large"], r["seed"]))

    with open(args.out / "fig3.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)

    points = []
    for label, _ in RATIOS:
        for phi_large in LARGE_FRACTIONS:
            phis = [r["phi"] for r in rows if r["ratio"] == label and r["phi_large"] == phi_large
                    and not math.isnan(r["phi"])]
            if not phis:
                continue
            sd = statistics.stdev(phis) if len(phis) > 1 else 0.0
            points.append({"ratio": label, "phi_large": phi_large, "samples": len(phis),
                           "phi_mean": statistics.fmean(phis), "phi_std": sd,
                           "phi_sem": sd / math.sqrt(len(phis))})
    with open(args.out / "fig3_summary.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(points[0]))
        writer.writeheader()
        for p in points:
            writer.writerow({k: (f"{v:.5f}" if isinstance(v, float) else v) for k, v in p.items()})
    for p in points:
        print(f"ratio {p['ratio']:>3}  phi_L {p['phi_large']:.1f}  phi {p['phi_mean']:.4f}"
              f" +- {p['phi_sem']:.4f} (sd {p['phi_std']:.4f}, {p['samples']} seeds)")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed (Debian: python3-matplotlib): no plot", file=sys.stderr)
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
    ax.set_title(f"Binary mixtures, N = {args.count}, $\\delta$ = {args.delta:g}, periodic box")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "fig3.png", dpi=150)
    print(f"wrote {args.out / 'fig3.png'}")


if __name__ == "__main__":
    main()
