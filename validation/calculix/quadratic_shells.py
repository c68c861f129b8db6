#!/usr/bin/env python3
"""Rewrites a CalculiX deck of linear shells (S4, S3) as quadratic shells (S8R, S6) on the SAME
element layout: one mid-side node per element edge, shared by the elements on that edge, at the
midpoint of the straight edge (so the geometry is that of the linear mesh).

Why: CalculiX expands every shell into a layer of solid elements (ccx 2.20 manual, "Shell
elements"): S4 into one C3D8I brick through the thickness, S8R into one C3D20R. With a single
linear brick across a thin wall the bending stiffness of C3D8I is too high at the in-plane sizes
of a car-body mesh (h / t = 10-40): on the 5 mm shell box it puts the panel modes 1-41 % above
plate theory and above carbody (validation/README.md "Which code is right on the box"). The
quadratic expansion does not lock, so ccx with S8R is CalculiX's own accurate answer on the
same layout, against which the frequencies of carbody's linear MITC4 shells can be checked.

Limits: decks whose elements are S4, S3 and point elements (MASS, ROTARYI: unchanged) only; a
beam (B31) or spring on shell edges would need its own quadratic form (B32 on the edge's mid-side
node), so such decks are refused. *NSET data lines other than the node definition are copied
unchanged (the new nodes belong to no set but NALL, the set of *NODE, if the deck names one).

usage: validation/calculix/quadratic_shells.py IN.inp OUT.inp
"""
import re
import sys

LINEAR_TO_QUADRATIC = {"S4": ("S8R", 4), "S3": ("S6", 3)}
UNCHANGED_TYPES = {"MASS", "ROTARYI"}


def keyword_options(line):
    """{'TYPE': 'S4', 'ELSET': 'SH_BOX'} of '*ELEMENT, TYPE=S4, ELSET=SH_BOX' (keys upper case)."""
    options = {}
    for part in line.split(",")[1:]:
        if "=" in part:
            key, value = part.split("=", 1)
            options[key.strip().upper()] = value.strip()
    return options


def convert(lines):
    """Lines of the quadratic deck and (number of corner nodes, mid-side nodes, elements)."""
    coordinates = {}  # node id -> (x, y, z), from every *NODE block
    block = None
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("**") or not stripped:
            continue
        if stripped.startswith("*"):
            block = stripped.split(",")[0].upper()
            continue
        if block == "*NODE":
            fields = [f for f in stripped.split(",") if f.strip()]
            coordinates[int(fields[0])] = tuple(float(f) for f in fields[1:4])

    next_id = max(coordinates) + 1
    midside = {}  # (smaller node, larger node) -> mid-side node id
    new_nodes = []

    def midside_node(a, b):
        nonlocal next_id
        key = (min(a, b), max(a, b))
        if key not in midside:
            midside[key] = next_id
            xa, xb = coordinates[a], coordinates[b]
            new_nodes.append((next_id, tuple(0.5 * (p + q) for p, q in zip(xa, xb))))
            next_id += 1
        return midside[key]

    out = []
    block, element_corners, n_elements = None, 0, 0
    node_block_end = None  # index in `out` after the first *NODE block (where mid-side nodes go)
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("*") and not stripped.startswith("**"):
            if block == "*NODE" and node_block_end is None:
                node_block_end = len(out)
            block = stripped.split(",")[0].upper()
            if block == "*ELEMENT":
                element_type = keyword_options(stripped).get("TYPE", "").upper()
                if element_type in LINEAR_TO_QUADRATIC:
                    quadratic, element_corners = LINEAR_TO_QUADRATIC[element_type]
                    line = re.sub(rf"(TYPE\s*=\s*){element_type}\b", rf"\g<1>{quadratic}", line,
                                  flags=re.IGNORECASE)
                elif element_type in UNCHANGED_TYPES:
                    element_corners = 0
                else:
                    sys.exit(f"quadratic_shells: *ELEMENT, TYPE={element_type} is not supported "
                             "(S4, S3, MASS, ROTARYI only: a beam on shell edges needs B32)")
            out.append(line)
            continue
        if block == "*ELEMENT" and element_corners and stripped and not stripped.startswith("**"):
            fields = [int(f) for f in stripped.split(",") if f.strip()]
            corners = fields[1:1 + element_corners]
            if len(corners) != element_corners:
                sys.exit(f"quadratic_shells: element line '{stripped}' has {len(corners)} nodes, "
                         f"expected {element_corners} (continuation lines are not supported)")
            edges = [midside_node(corners[i], corners[(i + 1) % element_corners])
                     for i in range(element_corners)]
            out.append(", ".join(str(v) for v in [fields[0]] + corners + edges) + "\n")
            n_elements += 1
            continue
        out.append(line)
    if node_block_end is None:
        sys.exit("quadratic_shells: the deck has no *NODE block")
    node_lines = [f"{i}, {x!r}, {y!r}, {z!r}\n" for i, (x, y, z) in new_nodes]
    out[node_block_end:node_block_end] = ["** mid-side nodes of the quadratic shells\n"] + node_lines
    return out, len(coordinates), len(new_nodes), n_elements


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.split("usage: ")[1])
    with open(sys.argv[1]) as f:
        lines = f.readlines()
    out, n_corner, n_midside, n_elements = convert(lines)
    with open(sys.argv[2], "w") as f:
        f.writelines(out)
    print(f"quadratic_shells: {n_elements} shells, {n_corner} nodes + {n_midside} mid-side nodes -> {sys.argv[2]}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
