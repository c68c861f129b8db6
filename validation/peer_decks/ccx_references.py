#!/usr/bin/env python3
"""CalculiX decks (S8R, quadratic 8-node shells) for converged references of two peer-deck plates
whose published frequencies are another program's coarse-mesh result:

  polygon SIZE [SIDES]   quarter of the clamped regular 12-gon of circumradius 3.5 (t = 0.125, E = 30e6,
                 nu = 0.3, rho = 0.3 x 2.59e-3): the plate that vega_fixed_circular_plate's
                 one-element-wide 30-degree sector actually meshes (its grids are on the circle,
                 its element edges are chords). Symmetry on x = 0 and y = 0, all six DOFs fixed
                 on the straight outer edges; meshed by the gmsh CLI (Frontal-Delaunay, Blossom
                 recombination) with target edge length SIZE. The quarter's modes are the 12-gon's
                 modes symmetric about both axes; the axisymmetric-like (0, 1) and (0, 2) modes are
                 the 1st and the 3rd. SIDES (default 3) polygon sides per quarter: 24 gives a
                 96-gon, a check of the set-up against the circle.
  free-plate NX NY   the pyn_plate_py_freefree plate 2 x 1 x 0.125 in, E = 2.9e7, nu = 0.32,
                 rho = 7.3315e-4, free; NX x NY S8R on a regular grid; modes 7-10 elastic.

CalculiX expands S8R into one layer of C3D20R through the thickness (a 3-D solid, not a
Reissner-Mindlin plate), so for the thick free plate (t/b = 1/8) its converged values differ from the
Reissner-Mindlin limit by a few tenths of a per cent (validation/README.md, "round 3").

usage: validation/peer_decks/ccx_references.py polygon 0.05 > p.inp && ccx -i p    (p.dat: Hz)
       validation/peer_decks/ccx_references.py free-plate 80 40 > f.inp && ccx -i f
"""
import math
import os
import subprocess
import sys
import tempfile


def polygon(size, sides_per_quarter=3, R=3.5):
    geo = [f"Point(1) = {{0, 0, 0, {size}}};"]
    for i in range(sides_per_quarter + 1):
        a = 0.5 * math.pi * i / sides_per_quarter
        geo.append(f"Point({i + 2}) = {{{R * math.cos(a):.15g}, {R * math.sin(a):.15g}, 0, {size}}};")
    points = list(range(1, sides_per_quarter + 3))
    for i, p in enumerate(points):
        geo.append(f"Line({i + 1}) = {{{p}, {points[(i + 1) % len(points)]}}};")
    geo += [f"Curve Loop(1) = {{{', '.join(str(i + 1) for i in range(len(points)))}}};",
            "Plane Surface(1) = {1};", "Recombine Surface{1};", "Mesh.SecondOrderIncomplete = 1;",
            "Mesh.ElementOrder = 2;", "Mesh.MshFileVersion = 2.2;"]
    with tempfile.TemporaryDirectory() as work:
        with open(os.path.join(work, "p.geo"), "w") as f:
            f.write("\n".join(geo) + "\n")
        subprocess.run(["gmsh", "-2", os.path.join(work, "p.geo"), "-o", os.path.join(work, "p.msh")],
                       check=True, capture_output=True)
        lines = open(os.path.join(work, "p.msh")).read().split("\n")
    start = lines.index("$Nodes")
    nodes = {}
    for line in lines[start + 2:start + 2 + int(lines[start + 1])]:
        t = line.split()
        nodes[int(t[0])] = (float(t[1]), float(t[2]))
    start = lines.index("$Elements")
    quads = []
    for line in lines[start + 2:start + 2 + int(lines[start + 1])]:
        t = list(map(int, line.split()))
        if t[1] == 16:  # 8-node quadrangle
            quads.append(t[3 + t[2]:])
        elif t[1] in (2, 9):
            sys.exit("gmsh left a triangle in the mesh; try another SIZE")
    used = sorted({v for q in quads for v in q})

    def on_outer_edge(p):
        for j in range(sides_per_quarter):
            mid = 0.5 * math.pi * (j + 0.5) / sides_per_quarter
            apothem = R * math.cos(0.25 * math.pi / sides_per_quarter)
            if abs(p[0] * math.cos(mid) + p[1] * math.sin(mid) - apothem) < 1e-7:
                return True
        return False

    out = ["*NODE"] + [f"{v},{nodes[v][0]:.12g},{nodes[v][1]:.12g},0" for v in used]
    out += ["*ELEMENT,TYPE=S8R,ELSET=EALL"]
    out += [f"{e + 1},{','.join(map(str, q))}" for e, q in enumerate(quads)]
    out += ["*NSET,NSET=CLAMPED"] + [str(v) for v in used if on_outer_edge(nodes[v])]
    out += ["*NSET,NSET=XSYM"] + [str(v) for v in used if abs(nodes[v][0]) < 1e-9]
    out += ["*NSET,NSET=YSYM"] + [str(v) for v in used if abs(nodes[v][1]) < 1e-9]
    out += ["*BOUNDARY", "CLAMPED,1,6", "XSYM,1,1", "XSYM,5,6", "YSYM,2,2", "YSYM,4,4", "YSYM,6,6",
            "*MATERIAL,NAME=STEEL", "*ELASTIC", "30e6,0.3", "*DENSITY", f"{0.3 * 2.59e-3:.12g}",
            "*SHELL SECTION,ELSET=EALL,MATERIAL=STEEL", "0.125", "*STEP", "*FREQUENCY", "6",
            "*END STEP"]
    return out


def free_plate(nx, ny):
    E, nu, rho, t = 2.9e7, 0.32, 7.3315e-4, 0.125
    def nid(i, j):
        return j * (2 * nx + 1) + i + 1
    out = ["*NODE"]
    for j in range(2 * ny + 1):
        for i in range(2 * nx + 1):
            if i % 2 == 0 or j % 2 == 0:  # corners and midsides of the 8-node quads
                out.append(f"{nid(i, j)},{2.0 * i / (2 * nx):.12g},{1.0 * j / (2 * ny):.12g},0")
    out.append("*ELEMENT,TYPE=S8R,ELSET=EALL")
    e = 0
    for j in range(0, 2 * ny, 2):
        for i in range(0, 2 * nx, 2):
            e += 1
            out.append(f"{e},{nid(i, j)},{nid(i + 2, j)},{nid(i + 2, j + 2)},{nid(i, j + 2)},"
                       f"{nid(i + 1, j)},{nid(i + 2, j + 1)},{nid(i + 1, j + 2)},{nid(i, j + 1)}")
    out += ["*MATERIAL,NAME=M", "*ELASTIC", f"{E},{nu}", "*DENSITY", f"{rho}",
            "*SHELL SECTION,ELSET=EALL,MATERIAL=M", f"{t}", "*STEP", "*FREQUENCY", "10", "*END STEP"]
    return out


def main():
    if len(sys.argv) >= 3 and sys.argv[1] == "polygon":
        sides = int(sys.argv[3]) if len(sys.argv) >= 4 else 3
        print("\n".join(polygon(float(sys.argv[2]), sides)))
    elif len(sys.argv) >= 4 and sys.argv[1] == "free-plate":
        print("\n".join(free_plate(int(sys.argv[2]), int(sys.argv[3]))))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
