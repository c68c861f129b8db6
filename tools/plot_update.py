#!/usr/bin/python3
"""Plots of `carbody update MODEL --targets T.yaml --out DIR`.

Usage: tools/plot_update.py DIR

Reads DIR/sensitivity.csv (relative sensitivities (p/f) df/dp, one row per target) and
DIR/history.csv (parameter values per iteration); writes DIR/sensitivity.png (the matrix as a
diverging colour map with the values printed) and DIR/history.png (each parameter relative to its
initial value, and the cost, per iteration).
Needs Debian's python3-matplotlib; run with /usr/bin/python3.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    return rows[0], rows[1:]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    header, rows = read(os.path.join(folder, "sensitivity.csv"))
    names, targets = header[1:], [row[0] for row in rows]
    values = [[float(v) for v in row[1:]] for row in rows]
    finite = [abs(v) for row in values for v in row if math.isfinite(v)]
    limit = max(finite) if finite else 1.0
    figure, axes = plt.subplots(figsize=(1.2 * len(names) + 3.0, 0.35 * len(targets) + 2.0))
    image = axes.imshow(values, cmap="RdBu_r", vmin=-limit, vmax=limit, aspect="auto")
    for i, row in enumerate(values):
        for j, v in enumerate(row):
            if math.isfinite(v):
                axes.text(j, i, "%.3f" % v, ha="center", va="center", fontsize=7)
    axes.set_xticks(range(len(names)))
    axes.set_xticklabels(names, rotation=45, ha="right", fontsize=8)
    axes.set_yticks(range(len(targets)))
    axes.set_yticklabels(targets, fontsize=8)
    axes.set_title("relative sensitivity (p/f) df/dp")
    figure.colorbar(image, ax=axes)
    figure.tight_layout()
    figure.savefig(os.path.join(folder, "sensitivity.png"), dpi=120)

    header, rows = read(os.path.join(folder, "history.csv"))
    iterations = [int(row[0]) for row in rows]
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for j, name in enumerate(header[2:]):
        series = [float(row[2 + j]) for row in rows]
        top.plot(iterations, [v / series[0] for v in series], marker="o", label=name)
    top.set_ylabel("value / initial")
    top.legend(fontsize=8)
    bottom.semilogy(iterations, [float(row[1]) for row in rows], marker="o")
    bottom.set_xlabel("iteration")
    bottom.set_ylabel("cost")
    figure.tight_layout()
    figure.savefig(os.path.join(folder, "history.png"), dpi=120)
    print(os.path.join(folder, "sensitivity.png"), os.path.join(folder, "history.png"))


if __name__ == "__main__":
    main()
