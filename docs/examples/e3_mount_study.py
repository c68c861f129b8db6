#!/usr/bin/env python3
"""Parameter study in one Python process: the default ICF coach (meshes/icf_coach/coach.yaml, the
model of tools/run-default.sh) is read once and solved, then the stiffness of its E3 transformer
mounts is scaled and the model solved again for each factor, without re-reading any file. Prints a
table and plots the E3 mode and the first vertical bending against the mount stiffness
(docs/python.md shows the output).

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/e3_mount_study.py [--out study.png]

The E3 mode is the mode with the largest share of its strain energy in E3's mounts (when that
share is at least --min-share, else the motion of E3 is spread over several modes): with
mass-normalised shapes the strain energy of a mode is phi^T K phi = omega^2, and a mount's part of
it is sum_i k_i (u_a - u_b)_i^2 in the spring axes (matplotlib: Debian package python3-matplotlib).
"""
import argparse
import os
import time

import numpy as np

import carbody

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def find_label(solution, text):
    """Index of the first mode labelled `text` (None if there is none)."""
    for i, label in enumerate(solution.labels):
        if label == text:
            return i
    return None


def mount_energy_shares(solution, coordinates, springs):
    """Per mode, the share of its strain energy (phi^T K phi = omega^2) in the given springs
    (elements/spring6.hpp): each node's motion carried rigidly to the spring's midpoint p,
    u(p) = u + theta x (p - x), then sum_i k_i (R (u_a(p) - u_b(p)))_i^2 over the 6 components,
    R the spring axes. Node ids -> rows of `coordinates` as in solution.node_ids."""
    index = {node_id: i for i, node_id in enumerate(solution.node_ids)}
    shapes = solution.shapes
    energy = np.zeros(solution.n_modes)
    for spring in springs:
        a = index[spring["node_a"]]
        b = index[spring["node_b"]] if spring["node_b"] is not None else None
        p = coordinates[a] if b is None else 0.5 * (coordinates[a] + coordinates[b])

        def at_p(node):
            u = shapes[:, node, :]
            return np.hstack([u[:, :3] + np.cross(u[:, 3:], p - coordinates[node]), u[:, 3:]])

        d = at_p(a) - (at_p(b) if b is not None else 0.0)
        local = np.hstack([d[:, :3] @ spring["axes"].T, d[:, 3:] @ spring["axes"].T])
        energy += local ** 2 @ spring["stiffness"]
    return np.where(solution.omega2 > 1e-6, energy / np.maximum(solution.omega2, 1e-6), 0.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", default=os.path.join(ROOT, "meshes", "icf_coach", "coach.yaml"))
    parser.add_argument("--item", default="E3", help="point mass whose mounts are scaled")
    parser.add_argument("--factors", type=float, nargs="+", default=[0.125, 0.25, 0.5, 1.0, 2.0])
    parser.add_argument("--fmax", type=float, default=35.0,
                        help="band top [Hz], above the E3 bounce mode at the stiffest mounts")
    parser.add_argument("--min-share", type=float, default=0.3,
                        help="mount energy share below which no mode is called the E3 mode")
    parser.add_argument("--out", default="e3_mount_study.png")
    args = parser.parse_args()

    start = time.perf_counter()
    model = carbody.load_model(args.model)
    item = model.point_mass(args.item)
    coordinates = model.coordinates
    mounts = [name for name in model.springs if name.startswith(args.item + "_mount")]
    k0 = {name: model.spring_stiffness(name) for name in mounts}
    print(f"{os.path.relpath(model.source)}: {model.n_nodes} nodes, {len(model.springs)} springs; {args.item} "
          f"{item['mass']:g} kg on {len(mounts)} mounts, kz = {k0[mounts[0]][2] / 1e6:.2f} MN/m "
          f"each (read in {time.perf_counter() - start:.1f} s)")

    rows = []
    header = ("factor", "kz/mount", f"{args.item} mode", "mount energy", "label of that mode",
              "1st v. bending", "modes", "solve")
    units = ("", "[MN/m]", "[Hz]", "", "", "[Hz]", "", "[s]")
    layout = "{:>6}  {:>8}  {:>9}  {:>12}  {:<36}  {:>14}  {:>5}  {:>5}"
    print()
    print(layout.format(*header))
    print(layout.format(*units))
    for factor in args.factors:
        for name in mounts:
            model.set_spring_stiffness(name, factor * k0[name])
        t0 = time.perf_counter()
        solution = carbody.solve(model, fmax=args.fmax)
        seconds = time.perf_counter() - t0
        if factor == args.factors[0]:
            summary = solution.summary
            print(f"  (first solve: {summary['request']['solved']}, Sturm count "
                  f"{summary['sturm_count']} at {summary['sturm_shift_hz']:.2f} Hz = modes found, "
                  f"max residual {summary['max_residual']:.1e})")
        share = mount_energy_shares(solution, coordinates, [model.spring(n) for n in mounts])
        bounce = int(np.argmax(share))
        bending = find_label(solution, "1st vertical bending")
        distinct = share[bounce] >= args.min_share
        rows.append((factor, solution.frequencies[bounce] if distinct else np.nan,
                     solution.frequencies[bending] if bending is not None else np.nan))
        print(layout.format(f"{factor:g}", f"{factor * k0[mounts[0]][2] / 1e6:.2f}",
                            f"{solution.frequencies[bounce]:.3f}" + ("" if distinct else "*"),
                            f"{share[bounce]:.2f}", solution.label_texts[bounce][:36],
                            f"{rows[-1][2]:.3f}",
                            solution.n_modes, f"{seconds:.1f}"))
    if any(np.isnan(row[1]) for row in rows):
        print(f"* no mode below {args.fmax:g} Hz has {args.min_share:g} of its strain energy in "
              f"the {args.item} mounts: the mode with the largest share is shown, not plotted")
    for name in mounts:
        model.set_spring_stiffness(name, k0[name])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    factors, bounce_hz, bending_hz = (np.array(column) for column in zip(*rows))
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.semilogx(factors, bounce_hz, "o-", label=f"{args.item} on its mounts (largest mount energy)")
    ax.semilogx(factors, bending_hz, "s-", label="1st vertical bending of the body")
    ax.set_xlabel(f"{args.item} mount stiffness / initial stiffness")
    ax.set_ylabel("frequency [Hz]")
    ax.set_xticks(factors)
    ax.set_xticklabels([f"{f:g}" for f in factors])
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title(f"ICF coach, free-free: {args.item} mount stiffness study")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"\nwrote {args.out}; {len(rows)} solves, {time.perf_counter() - start:.1f} s in one "
          f"process")


if __name__ == "__main__":
    main()
