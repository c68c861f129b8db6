#!/usr/bin/env python3
"""Where carbody and CalculiX 2.20 differ on the coach: a shell-beam junction (validation/README.md,
"CalculiX cross-check of the coach").

A cantilever steel plate 0.6 x 0.3 m, t = 5 mm (E = 2.1e11 Pa, nu = 0.3, rho = 7850 kg/m^3),
clamped at x = 0, meshed nx x ny S4; with a RECT 0.02 (n1 = z) x 0.04 m B31 beam along the edge
y = 0 sharing the edge nodes; the beam alone; and a narrow strip 0.6 x 0.04 m with the beam on its
centre line, whose first bending mode is the Euler-Bernoulli composite cantilever (an analytic
reference for the junction). Each deck is solved by ccx and by
`carbody solve DECK.inp`; prints per deck the first 10 frequencies of both and their difference
(carbody - ccx) / ccx.

usage: validation/calculix/junction_study.py [--carbody build/carbody] [--work DIR]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from coach_vs_ccx import ROOT, ccx_frequencies  # noqa: E402

MATERIAL = ["*MATERIAL, NAME=STEEL", "*ELASTIC", "2.1e11, 0.3", "*DENSITY", "7850."]


def plate(nx, ny, lx=0.6, ly=0.3):
    lines = ["*NODE, NSET=NALL"]
    for j in range(ny + 1):
        for i in range(nx + 1):
            lines.append(f"{j * (nx + 1) + i + 1}, {lx * i / nx:.9g}, {ly * j / ny:.9g}, 0")
    lines.append("*ELEMENT, TYPE=S4, ELSET=PLATE")
    element = 1
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i + 1
            lines.append(f"{element}, {a}, {a + 1}, {a + nx + 2}, {a + nx + 1}")
            element += 1
    lines += MATERIAL + ["*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL", "0.005", "*NSET, NSET=CLAMP"]
    lines += [str(j * (nx + 1) + 1) for j in range(ny + 1)]
    return lines


def edge_beam(nx):
    return (["*ELEMENT, TYPE=B31, ELSET=BEAM"] + [f"{100000 + i}, {i + 1}, {i + 2}" for i in range(nx)] +
            ["*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT", "0.02, 0.04", "0., 0., 1."])


def step(n_modes):
    return ["*BOUNDARY", "CLAMP, 1, 6", "*STEP", "*FREQUENCY", str(n_modes), "*END STEP"]


def strip_with_beam(nx=24):
    """A plate strip 0.6 x 0.04 m (nx x 2 S4) with the beam on its centre line y = 0.02."""
    lines = plate(nx, 2, 0.6, 0.04)
    centre = nx + 1  # first node of row 1
    lines += ["*ELEMENT, TYPE=B31, ELSET=BEAM"] + [f"{100000 + i}, {centre + i + 1}, {centre + i + 2}" for i in range(nx)]
    return lines + ["*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT", "0.02, 0.04", "0., 0., 1."] + step(6)


def strip_analytic():
    """Euler-Bernoulli cantilever of the strip + beam: f1 = (1.8751^2 / 2 pi) sqrt(EI / (m L^4)),
    EI = E (I_beam + I_strip), m = rho (A_beam + A_strip) [Hz]."""
    E, L, rho = 2.1e11, 0.6, 7850.0
    EI = E * (0.04 * 0.02 ** 3 / 12 + 0.04 * 0.005 ** 3 / 12)
    m = rho * (0.02 * 0.04 + 0.04 * 0.005)
    return 1.875104 ** 2 / (2 * math.pi) * math.sqrt(EI / (m * L ** 4))


def decks():
    yield "plate alone, 24 x 12 S4", plate(24, 12) + step(10)
    yield "strip 0.6 x 0.04 m alone, 24 x 2 S4 (Euler-Bernoulli f1 = 11.60 Hz)", plate(24, 2, 0.6, 0.04) + step(6)
    yield f"strip 0.6 x 0.04 m + centre beam, 24 x 2 (Euler-Bernoulli f1 = {strip_analytic():.2f} Hz)", strip_with_beam()
    nodes = ["*NODE, NSET=NALL"] + [f"{i + 1}, {0.6 * i / 24:.9g}, 0, 0" for i in range(25)]
    yield "beam alone, 24 B31", nodes + edge_beam(24) + MATERIAL + ["*NSET, NSET=CLAMP", "1"] + step(6)
    for nx, ny in [(12, 6), (24, 12), (48, 24)]:
        yield f"plate + edge beam, {nx} x {ny}", plate(nx, ny) + edge_beam(nx) + step(10)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--carbody", default=os.path.join(ROOT, "build", "carbody"))
    parser.add_argument("--work", help="work directory (default: a new temporary directory)")
    args = parser.parse_args()
    work = os.path.abspath(args.work or tempfile.mkdtemp(prefix="junction_study_"))
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    print("| model | mode: carbody / ccx [Hz] (difference) |")
    print("|---|---|")
    for k, (title, lines) in enumerate(decks()):
        name = f"deck{k}"
        open(os.path.join(work, name + ".inp"), "w").write("\n".join(lines) + "\n")
        subprocess.run(["ccx", "-i", name], cwd=work, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       check=True)
        reference = ccx_frequencies(os.path.join(work, name + ".dat"))
        subprocess.run([os.path.abspath(args.carbody), "solve", name + ".inp", "--fmax", "3000", "--max-modes",
                        str(len(reference)), "--out", name + "_carbody", "-q"], cwd=work, env=env,
                       stderr=subprocess.DEVNULL, check=True)
        computed = json.load(open(os.path.join(work, name + "_carbody", "summary.json")))["frequencies_hz"]
        cells = [f"{i + 1}: {a:.2f} / {b:.2f} ({100 * (a - b) / b:+.1f} %)" for i, (a, b) in enumerate(zip(computed, reference))]
        print(f"| {title} | {'; '.join(cells)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
