#!/usr/bin/python3
"""Writes examples/diameters.txt: 200 diameters spread evenly over [1, 2] mm.

Deterministic (no random numbers): the i-th diameter is 1 mm + 1 mm * frac(i * golden ratio),
rounded to 4 significant digits, so the sizes are well mixed along the file.
"""
import pathlib

COUNT = 200
GOLDEN = (5 ** 0.5 - 1) / 2

lines = [
    "# Sphere diameters in metres, one per line (made by scripts/make_example_diameters.py).",
    f"# {COUNT} diameters spread evenly over [1, 2] mm.",
]
for i in range(COUNT):
    d = 1.0e-3 * (1.0 + (i * GOLDEN) % 1.0)
    lines.append(f"{d:.4g}")
path = pathlib.Path(__file__).resolve().parent.parent / "examples" / "diameters.txt"
path.write_text("\n".join(lines) + "\n", encoding="ascii")
print(f"wrote {path}")
