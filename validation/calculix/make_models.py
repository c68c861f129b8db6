#!/usr/bin/env python3
"""Writes three models of the CalculiX cross-check (run.sh): cantilever.inp and frame.inp (B31),
and coupled.inp (plate.inp with two couplings and point masses).

Both are steel (E = 2.1e11 Pa, nu = 0.3, rho = 7850 kg/m^3) with a RECT 0.04 (n1) x 0.06 (n2) m
section. The meshes are fine (80 elements on the cantilever, 40 per frame member) because
CalculiX expands each B31 into one C3D8I brick per element: with 10 elements per member its
linear bricks are 1-3 % stiff in the higher bending modes (measured, see validation/README.md).

coupled.inp: plate.inp plus a 1.5 kg MASS on a reference node 0.1 m beyond the free edge, tied by
*COUPLING + *KINEMATIC (DOFs 1-3: CalculiX's maximum; the reference's rotation still enters) to the
two last node rows (a line alone would leave the rotation about it massless: a mechanism), and a
2 kg MASS on a *DISTRIBUTING COUPLING (DCOUP3D) reference averaging 4 nodes with weights 1, 2, 2, 1.

usage: python3 make_models.py   (writes the files next to this script)
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
MATERIAL = "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850.\n"


def cantilever(n=80, length=2.0):
    lines = [f"** Cantilever along x, L = {length} m, RECT 0.04 (n1 = y) x 0.06 (n2 = z) m, {n} B31; x = 0 clamped.",
             "** SI units. Written by make_beam_models.py. Band below the first torsion mode (341 Hz).",
             "*NODE, NSET=NALL"]
    lines += [f"{i + 1}, {length * i / n:.9g}, 0, 0" for i in range(n + 1)]
    lines.append("*ELEMENT, TYPE=B31, ELSET=BEAM")
    lines += [f"{i + 1}, {i + 1}, {i + 2}" for i in range(n)]
    lines.append(MATERIAL.rstrip())
    lines += ["*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT", "0.04, 0.06", "0., 1., 0.",
              "*BOUNDARY", "1, 1, 6", "*STEP", "*FREQUENCY", "7, 0., 300.", "*END STEP"]
    return "\n".join(lines) + "\n"


def frame(n=40, height=1.5, a=2.0, b=1.0):
    corners = [(0.0, 0.0), (a, 0.0), (a, b), (0.0, b)]
    ids, coords = {}, []

    def node(p):
        k = tuple(round(c, 9) for c in p)
        if k not in ids:
            ids[k] = len(ids) + 1
            coords.append(p)
        return ids[k]

    columns, top = [], []
    for x, y in corners:
        prev = node((x, y, 0.0))
        for i in range(1, n + 1):
            cur = node((x, y, height * i / n))
            columns.append((prev, cur))
            prev = cur
    for c in range(4):
        (x0, y0), (x1, y1) = corners[c], corners[(c + 1) % 4]
        prev = node((x0, y0, height))
        for i in range(1, n + 1):
            t = i / n
            cur = node((x0 + (x1 - x0) * t, y0 + (y1 - y0) * t, height))
            top.append((prev, cur))
            prev = cur
    lines = [f"** Table frame: 4 steel columns {height} m high at the corners of {a} m x {b} m, 4 top beams;",
             f"** RECT 0.04 (n1) x 0.06 (n2); {n} B31 per member; column bases clamped. SI units.",
             "** Written by make_beam_models.py.", "*NODE, NSET=NALL"]
    lines += [f"{i + 1}, {p[0]:.9g}, {p[1]:.9g}, {p[2]:.9g}" for i, p in enumerate(coords)]
    lines.append("*ELEMENT, TYPE=B31, ELSET=COLUMNS")
    e = 0
    for p, q in columns:
        e += 1
        lines.append(f"{e}, {p}, {q}")
    lines.append("*ELEMENT, TYPE=B31, ELSET=TOP")
    for p, q in top:
        e += 1
        lines.append(f"{e}, {p}, {q}")
    lines += ["*NSET, NSET=BASE", ", ".join(str(ids[(x, y, 0.0)]) for x, y in corners), MATERIAL.rstrip(),
              "*BEAM SECTION, ELSET=COLUMNS, MATERIAL=STEEL, SECTION=RECT", "0.04, 0.06", "1., 0., 0.",
              "*BEAM SECTION, ELSET=TOP, MATERIAL=STEEL, SECTION=RECT", "0.04, 0.06", "0., 0., 1.",
              "*BOUNDARY", "BASE, 1, 6", "*STEP", "*FREQUENCY", "10, 0., 200.", "*END STEP"]
    return "\n".join(lines) + "\n"


def coupled():
    with open(os.path.join(HERE, "plate.inp")) as f:
        plate = f.read()
    head, rest = plate.split("*MATERIAL", 1)
    head = head.replace("** Cantilever steel plate", "** Coupled plate (make_models.py): the cantilever steel plate", 1)
    tip = "25, 50, 75, 100, 125, 150, 175, 200, 225, 250, 275, 300, 325"
    inner = "24, 49, 74, 99, 124, 149, 174, 199, 224, 249, 274, 299, 324"
    head += ("*NODE, NSET=REFS\n1001, 0.7, 0.15, 0.05\n1002, 0.3, 0.15, 0.08\n"
             "*ELEMENT, TYPE=MASS, ELSET=TIPMASS\n2001, 1001\n*ELEMENT, TYPE=MASS, ELSET=MIDMASS\n2002, 1002\n"
             "*ELEMENT, TYPE=DCOUP3D, ELSET=DC\n2003, 1002\n"
             f"*NSET, NSET=TIP\n{tip}\n{inner}\n")
    couplings = ("*MASS, ELSET=TIPMASS\n1.5\n*MASS, ELSET=MIDMASS\n2.0\n"
                 "*SURFACE, NAME=TIPS, TYPE=NODE\nTIP\n"
                 "*COUPLING, REF NODE=1001, SURFACE=TIPS, CONSTRAINT NAME=C1\n*KINEMATIC\n1, 3\n"
                 "*DISTRIBUTING COUPLING, ELSET=DC\n161, 1.\n163, 2.\n211, 2.\n213, 1.\n")
    return head + "*MATERIAL" + rest.replace("*BOUNDARY", couplings + "*BOUNDARY", 1)


if __name__ == "__main__":
    for name, text in (("cantilever.inp", cantilever()), ("frame.inp", frame()), ("coupled.inp", coupled())):
        with open(os.path.join(HERE, name), "w") as f:
            f.write(text)
