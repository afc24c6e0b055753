"""What the studies built on `pebblepack sweep` share: running the sweep, writing a summary
table, and matplotlib when it is there (Debian: python3-matplotlib)."""
import csv
import subprocess
import sys


def run_sweep(pebblepack, config, varies, samples, work, threads=None):
    """Runs `pebblepack sweep CONFIG --vary K=V1,V2,... --samples K -o WORK` (resuming what is
    in WORK already); exits with its code unless every run finished or some failed (5: the
    table says which)."""
    command = [str(pebblepack), "sweep", str(config)]
    for key, values in varies:
        command += ["--vary", key + "=" + ",".join(values)]
    command += ["--samples", str(samples), "-o", str(work)]
    if threads:
        command += ["--threads", str(threads)]
    print("$", " ".join(command), file=sys.stderr)
    result = subprocess.run(command)
    if result.returncode not in (0, 5):
        sys.exit(result.returncode)


def write_summary_csv(path, points):
    """One row per point; the phi columns with 5 decimals."""
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(points[0]))
        writer.writeheader()
        for p in points:
            writer.writerow({k: (f"{v:.5f}" if k.startswith("phi") and isinstance(v, float)
                                 else v) for k, v in p.items()})


def pyplot():
    """matplotlib.pyplot on the Agg backend, or None (said on stderr) when it is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed (Debian: python3-matplotlib): no plot", file=sys.stderr)
        return None
    return plt
