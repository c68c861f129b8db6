#!/usr/bin/env python3
"""The vega_fixed_circular_plate peer deck (30-degree sector of the clamped circular plate a = 3.5,
t = 0.125, CORD2C grids, SPC 246 on the radial edges, CTRIA3 fan at the centre, CQUAD4 outside)
with NR elements along the radius and M across the sector, to stdout. `circular_plate_sector.py 7 1`
is the published deck's mesh (same frequencies to the digits). Used for the mesh studies in
validation/README.md ("Coarse-mesh shells"); reference: mindlin_references.py (the circle) and
ccx_references.py polygon (the 12-gon that the deck's one-element-wide sector meshes).

Options (diagnostics, any order after NR M):
  chord   grids across the sector on the straight chord between the two radial edges instead of
          on the arc: the mesh then covers the same regular 12-gon as the published deck at any M
          (M = 1 is the same mesh either way), so refining converges to the 12-gon's frequencies
  tri     each CQUAD4 split into two CTRIA3 (an all-triangle mesh of the same grids)
  lumped  no PARAM COUPMASS (lumped mass) instead of COUPMASS 1

usage: validation/peer_decks/circular_plate_sector.py NR M [chord] [tri] [lumped] > deck.bdf
"""
import math
import sys

nr, m = int(sys.argv[1]), int(sys.argv[2])
options = set(sys.argv[3:])
unknown = options - {"chord", "tri", "lumped"}
if unknown:
    sys.exit(f"unknown option(s) {sorted(unknown)}; see the usage in the file")
R = 3.5


def f(x):  # nastran 8-char field, as many digits as fit
    for digits in range(6, 0, -1):
        s = f"{x:.{digits}g}" if "chord" not in options else f"{x:.{digits}f}"
        if len(s) <= 8:
            return s.ljust(8)
    sys.exit(f"{x} does not fit an 8-character field")


L = ["SOL 103","CEND","METHOD = 1","SPC = 20","BEGIN BULK",
     "CORD2C  100             0.0     0.0     0.0     0.0     0.0     1.0     +000001",
     "+000001 1.0     0.0     0.0"]
ids = {}
def gid(i, j):
    return ids[(i, j)]
n = 1; ids[(0, 0)] = 1
L.append(f"GRID    {1:<8d}100     0.0     0.0     0.0     100     ")
for i in range(1, nr + 1):
    for j in range(m + 1):
        n += 1; ids[(i, j)] = n
        r, theta = R * i / nr, 30.0 * j / m
        if "chord" in options:  # point j/m of the way along the chord, in (r, theta)
            s = j / m
            x = r * (1 - s + s * math.cos(math.pi / 6))
            y = r * s * math.sin(math.pi / 6)
            r, theta = math.hypot(x, y), math.degrees(math.atan2(y, x))
        L.append(f"GRID    {n:<8d}100     {f(r)}{f(theta)}0.0     100     ")
e = 0
for j in range(m):
    e += 1; L.append(f"CTRIA3  {e:<8d}20      {1:<8d}{gid(1,j):<8d}{gid(1,j+1):<8d}")
for i in range(1, nr):
    for j in range(m):
        a, b, c, d = gid(i, j), gid(i + 1, j), gid(i + 1, j + 1), gid(i, j + 1)
        if "tri" in options:
            e += 1; L.append(f"CTRIA3  {e:<8d}20      {a:<8d}{b:<8d}{c:<8d}")
            e += 1; L.append(f"CTRIA3  {e:<8d}20      {a:<8d}{c:<8d}{d:<8d}")
        else:
            e += 1; L.append(f"CQUAD4  {e:<8d}20      {a:<8d}{b:<8d}{c:<8d}{d:<8d}")
L += ["EIGRL   1                       3","MAT1    30      30.+6           .3      .3"]
if "lumped" not in options:
    L.append("PARAM   COUPMASS1")
L += ["PARAM   WTMASS  2.59-3","PSHELL  20      30      0.125   30              30",
      "SPC     20      1       1456    0.0"]
for j in range(m + 1):
    L.append(f"SPC     20      {gid(nr,j):<8d}123456  0.0")
for i in range(1, nr):
    for j in (0, m):
        L.append(f"SPC     20      {gid(i,j):<8d}246     0.0")
L.append("ENDDATA")
print("\n".join(L))
