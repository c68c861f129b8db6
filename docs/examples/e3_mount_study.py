#!/usr/bin/env python3
"""Parameter study in one Python process: the default ICF coach (meshes/icf_coach/coach.yaml) is
read once, solved, then its E3 transformer mounts are made softer and stiffer and the model is
solved again each time, without re-reading any file. Plots the E3 equipment mode and the first
vertical bending against the mount stiffness (docs/python.md shows the output).

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/e3_mount_study.py [--out study.png]

(matplotlib: Debian package python3-matplotlib.)
"""
import argparse
import os
import time

import numpy as np

import carbody

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def find_mode(solution, text):
    """Index of the first mode whose label contains `text` (None if there is none)."""
    for i, label in enumerate(solution.labels):
        if text in label:
            return i
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", default=os.path.join(ROOT, "meshes", "icf_coach", "coach.yaml"))
    parser.add_argument("--factors", type=float, nargs="+", default=[0.25, 0.5, 1.0, 2.0, 4.0])
    parser.add_argument("--fmax", type=float, default=35.0,
                        help="band top [Hz]: above the stiffest E3 mode (default 35)")
    parser.add_argument("--out", default="e3_mount_study.png")
    args = parser.parse_args()

    start = time.perf_counter()
    model = carbody.load_model(args.model)
    mounts = [name for name in model.springs if name.startswith("E3_mount")]
    k0 = {name: model.spring_stiffness(name) for name in mounts}
    print(f"{model.source}: {model.n_nodes} nodes, {len(model.springs)} springs, "
          f"E3 on {len(mounts)} mounts, kz = {k0[mounts[0]][2]:.4g} N/m each "
          f"(read in {time.perf_counter() - start:.1f} s)")

    t0 = time.perf_counter()
    base = carbody.solve(model, fmax=args.fmax)
    summary = base.summary
    print(f"baseline: {summary['request']['solved']}: {base.n_modes} modes, Sturm count "
          f"{summary['sturm_count']} at {summary['sturm_shift_hz']:.2f} Hz, max residual "
          f"{summary['max_residual']:.1e}, {summary['rigid_modes']['found']} rigid modes "
          f"({time.perf_counter() - t0:.1f} s)")
    for i in range(6, 16):
        print(f"  mode {i + 1:2d} {base.frequencies[i]:8.4f} Hz  {base.label_texts[i]}")

    rows = []
    print("\n factor  kz per mount  E3 mode  label fraction  1st vert. bending  modes  solve")
    print("            [MN/m]       [Hz]                       [Hz]                     [s]")
    for factor in args.factors:
        for name in mounts:
            model.set_spring_stiffness(name, factor * k0[name])
        t0 = time.perf_counter()
        solution = base if factor == 1.0 else carbody.solve(model, fmax=args.fmax)
        seconds = 0.0 if factor == 1.0 else time.perf_counter() - t0
        e3 = find_mode(solution, "equipment: E3")
        bending = find_mode(solution, "1st vertical bending")
        rows.append((factor,
                     solution.frequencies[e3] if e3 is not None else np.nan,
                     solution.frequencies[bending] if bending is not None else np.nan,
                     solution.n_modes))
        share = solution.label_fractions[e3] if e3 is not None else np.nan
        print(f"{factor:7g}  {factor * k0[mounts[0]][2] / 1e6:12.2f}  {rows[-1][1]:7.3f}  "
              f"{share:14.2f}  {rows[-1][2]:17.3f}  {solution.n_modes:5d}  {seconds:5.1f}")
    for name in mounts:
        model.set_spring_stiffness(name, k0[name])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    factors, e3_hz, bending_hz, _ = (np.array(column) for column in zip(*rows))
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.semilogx(factors, e3_hz, "o-", label="equipment: E3 (transformer on its mounts)")
    ax.semilogx(factors, bending_hz, "s-", label="1st vertical bending of the body")
    ax.set_xlabel("E3 mount stiffness / initial stiffness")
    ax.set_ylabel("frequency [Hz]")
    ax.set_xticks(factors)
    ax.set_xticklabels([f"{f:g}" for f in factors])
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title("ICF coach, free-free: E3 mount stiffness study")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}; total {time.perf_counter() - start:.1f} s in one process")


if __name__ == "__main__":
    main()
