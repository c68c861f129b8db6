#!/usr/bin/env python3
"""Unit test of quadratic_shells.py (no CalculiX needed): mid-side nodes shared across element
edges, placed at the edge midpoints, in the Abaqus/CalculiX node order of S8R and S6
(corners 1-4, then the mid-side nodes of edges 1-2, 2-3, 3-4, 4-1; S6: 1-2, 2-3, 3-1), point
elements unchanged, beams refused."""
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import quadratic_shells  # noqa: E402

# Two unit quads side by side (x = 0..2, y = 0..1) and a triangle on the right edge of the second.
DECK = """** test deck
*NODE, NSET=NALL
1, 0., 0., 0.
2, 1., 0., 0.
3, 2., 0., 0.
4, 0., 1., 0.
5, 1., 1., 0.
6, 2., 1., 0.
7, 3., 0.5, 0.
*ELEMENT, TYPE=S4, ELSET=QUADS
1, 1, 2, 5, 4
2, 2, 3, 6, 5
*ELEMENT, TYPE=S3, ELSET=TRIS
3, 3, 7, 6
*ELEMENT, TYPE=MASS, ELSET=POINT
4, 7
*SHELL SECTION, ELSET=QUADS, MATERIAL=STEEL
0.005
*STEP
*FREQUENCY
10
*END STEP
"""


def parse(lines):
    """(coordinates by node id, {element id: (type, nodes)})."""
    nodes, elements, block, element_type = {}, {}, None, None
    for line in lines:
        s = line.strip()
        if not s or s.startswith("**"):
            continue
        if s.startswith("*"):
            block = s.split(",")[0].upper()
            element_type = quadratic_shells.keyword_options(s).get("TYPE")
            continue
        fields = [f.strip() for f in s.split(",") if f.strip()]
        if block == "*NODE":
            nodes[int(fields[0])] = tuple(float(f) for f in fields[1:4])
        elif block == "*ELEMENT":
            elements[int(fields[0])] = (element_type, [int(f) for f in fields[1:]])
    return nodes, elements


class QuadraticShellsTest(unittest.TestCase):
    def test_midside_nodes_shared_and_ordered(self):
        out, n_corner, n_midside, n_elements = quadratic_shells.convert(DECK.splitlines(True))
        # Edges: quad 1 four, quad 2 three new (2-5 shared), triangle two new (3-6 shared): 9.
        self.assertEqual((n_corner, n_midside, n_elements), (7, 9, 3))
        nodes, elements = parse(out)
        self.assertEqual(len(nodes), 16)
        self.assertEqual(elements[1][0], "S8R")
        self.assertEqual(elements[3][0], "S6")
        self.assertEqual(elements[4], ("MASS", [7]))
        for element_id in (1, 2, 3):
            kind, connectivity = elements[element_id]
            corners = 4 if kind == "S8R" else 3
            self.assertEqual(len(connectivity), 2 * corners)
            for i in range(corners):
                a, b = nodes[connectivity[i]], nodes[connectivity[(i + 1) % corners]]
                middle = nodes[connectivity[corners + i]]
                for k in range(3):
                    self.assertAlmostEqual(middle[k], 0.5 * (a[k] + b[k]))
        # The shared edges carry one node: quad 1's edge 2-3 (nodes 2, 5) is quad 2's edge 4-1.
        self.assertEqual(elements[1][1][5], elements[2][1][7])
        # Quad 2's edge 2-3 (nodes 3, 6) is the triangle's edge 3-1 (nodes 6, 3).
        self.assertEqual(elements[2][1][5], elements[3][1][5])
        # The new nodes are in the *NODE block (NALL), before the first element block.
        node_block = next(i for i, l in enumerate(out) if l.startswith("*NODE"))
        first_element = next(i for i, l in enumerate(out) if l.startswith("*ELEMENT"))
        between = [l for l in out[node_block + 1:first_element] if not l.startswith("**")]
        self.assertEqual(len(between), 16)
        self.assertFalse(any(l.startswith("*") for l in between))

    def test_beam_refused(self):
        deck = DECK.replace("*ELEMENT, TYPE=MASS, ELSET=POINT\n4, 7\n", "*ELEMENT, TYPE=B31, ELSET=BEAM\n4, 1, 2\n")
        with tempfile.TemporaryDirectory() as work:
            source = os.path.join(work, "in.inp")
            with open(source, "w") as f:
                f.write(deck)
            script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "quadratic_shells.py")
            result = subprocess.run([sys.executable, script, source, os.path.join(work, "out.inp")],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("B31", result.stderr)
            self.assertFalse(os.path.exists(os.path.join(work, "out.inp")))


if __name__ == "__main__":
    unittest.main()
