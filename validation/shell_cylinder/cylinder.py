#!/usr/bin/env python3
"""Thin cylinder R = 15, H = 90, t = 0.125 (in), E = 1e7 psi, nu = 0.3, rho = 0.101 lb/in^3 x
WTMASS 0.00259 (the geometry and material of the MSC NAS101 problem A deck, without its top mass),
clamped at z = 0 and free at z = H, or free-free.

  cylinder.py deck  S4|S8R NA NL [free]   writes the deck (NA quads around, NL along) to stdout
  cylinder.py check [--carbody build/carbody]
      solves the S4 meshes of reference.json with carbody and prints a Markdown table against the
      converged CalculiX S8R reference; exit 1 when a gated mesh is off its tolerance.

S8R decks put the mid-side nodes on the true circle; S4 decks have their nodes on the circle
(flat facets). Reference (reference.json): `cylinder.py deck S8R 80 40 > c80.inp; ccx -i c80`
(and with `free`).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
R, H, T = 15.0, 90.0, 0.125
DENSITY = 0.101 * 0.00259


def deck(element, na, nl, free=False):
    quadratic = element == "S8R"
    step = 2 if quadratic else 1
    ids, lines = {}, ["*NODE, NSET=NALL"]
    for j in range(step * nl + 1):
        for i in range(step * na):
            if quadratic and i % 2 == 1 and j % 2 == 1:
                continue
            ids[(i, j)] = len(ids) + 1
            a = 2.0 * math.pi * i / (step * na)
            lines.append(f"{ids[(i, j)]}, {R * math.cos(a):.12g}, {R * math.sin(a):.12g}, "
                         f"{H * j / (step * nl):.12g}")
    node = lambda i, j: ids[(i % (step * na), j)]
    lines.append(f"*ELEMENT, TYPE={element}, ELSET=WALL")
    n = 0
    for j in range(0, step * nl, step):
        for i in range(0, step * na, step):
            n += 1
            corners = [node(i, j), node(i + step, j), node(i + step, j + step), node(i, j + step)]
            if quadratic:
                corners += [node(i + 1, j), node(i + 2, j + 1), node(i + 1, j + 2), node(i, j + 1)]
            lines.append(f"{n}, " + ", ".join(str(c) for c in corners))
    lines += ["*MATERIAL, NAME=AL", "*ELASTIC", "1.e7, 0.3", "*DENSITY", f"{DENSITY:.8g}",
              "*SHELL SECTION, ELSET=WALL, MATERIAL=AL", f"{T}"]
    if not free:
        lines += ["*NSET, NSET=BASE"] + [str(node(i, 0)) for i in range(step * na)]
        lines += ["*BOUNDARY", "BASE, 1, 6"]
    lines += ["*STEP", "*FREQUENCY", f"{26 if free else 20}, 0., 200.", "*END STEP"]
    return "\n".join(lines) + "\n"


def solve(carbody, na, nl, free, work):
    path = os.path.join(work, f"cyl_{na}x{nl}{'_free' if free else ''}.inp")
    with open(path, "w") as f:
        f.write(deck("S4", na, nl, free))
    out = path + ".out"
    run = subprocess.run([carbody, "solve", path, "--out", out, "-q", "--fmax", "200",
                          "--max-modes", "40"], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"carbody failed on {path}: {run.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)["frequencies_hz"]


def check(carbody):
    with open(os.path.join(HERE, "reference.json")) as f:
        ref = json.load(f)
    failed = []
    with tempfile.TemporaryDirectory() as work:
        for case in ref["cases"]:
            reference = case["reference_hz"]
            skip = case.get("skip_rigid_modes", 0)
            print(f"\n### {case['name']} ({case['supports']}), reference {ref['reference_solver']}\n")
            header = "| mode | reference [Hz] |"
            rule = "|---|---|"
            results = []
            for mesh in case["meshes"]:
                na, nl = mesh["around"], mesh["along"]
                computed = solve(carbody, na, nl, case["supports"] == "free-free", work)[skip:]
                results.append((mesh, computed))
                header += f" {na} x {nl} quads [Hz] (error) |"
                rule += "---|"
            print(header)
            print(rule)
            for k, r in enumerate(reference):
                row = f"| {k + 1} | {r:.4f} |"
                for mesh, computed in results:
                    error = (computed[k] - r) / r
                    row += f" {computed[k]:.3f} ({100 * error:+.2f} %) |"
                    tolerance = mesh.get("tolerance_relative")
                    if tolerance is not None and k < mesh.get("gated_modes", len(reference)) \
                            and abs(error) > tolerance:
                        failed.append(f"{case['name']} {na}x{nl} mode {k + 1} ({100 * error:+.2f} %)")
                print(row)
    if failed:
        print("\nabove tolerance: " + ", ".join(failed))
        return 1
    print("\nall gated modes within tolerance")
    return 0


def main():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("deck")
    d.add_argument("element", choices=["S4", "S8R"])
    d.add_argument("around", type=int)
    d.add_argument("along", type=int)
    d.add_argument("free", nargs="?", default="")
    c = sub.add_parser("check")
    c.add_argument("--carbody", default=os.path.join(HERE, "../../build/carbody"))
    args = parser.parse_args()
    if args.command == "deck":
        sys.stdout.write(deck(args.element, args.around, args.along, args.free == "free"))
        return 0
    return check(args.carbody)


if __name__ == "__main__":
    sys.exit(main())
