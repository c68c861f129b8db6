#!/usr/bin/env python3
"""Tests of the Python module `carbody` (python/carbody_module.cpp), run by ctest with
/usr/bin/python3 and PYTHONPATH=build/python. References: Euler-Bernoulli free-free beam
(Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1: beta_n L = 4.73004074,
7.85320462), a mass on a grounded spring (f = sqrt(k/m)/2pi, effective mass = m), Kirchhoff plate
bending (frequencies proportional to the thickness), the CLI's own messages for bad input.

    PYTHONPATH=build/python python3 python/tests/test_carbody.py --carbody build/carbody
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import carbody

CARBODY_BINARY = None

E, NU, RHO = 2.1e11, 0.3, 7850.0
LENGTH, AREA, IY, IZ, J = 20.0, 0.006, 1.8e-6, 5e-6, 2.5e-6


def write_line_mesh(path, n_elements, length):
    """Gmsh MSH 2.2 ASCII: nodes 1..n+1 on the x axis, 2-node lines in physical group 1 "beam",
    node 1 in physical point 2 "start"."""
    with open(path, "w") as f:
        f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n")
        f.write('1 1 "beam"\n0 2 "start"\n$EndPhysicalNames\n$Nodes\n%d\n' % (n_elements + 1))
        for i in range(n_elements + 1):
            f.write("%d %.17g 0 0\n" % (i + 1, length * i / n_elements))
        f.write("$EndNodes\n$Elements\n%d\n" % (n_elements + 1))
        for i in range(n_elements):
            f.write("%d 1 2 1 1 %d %d\n" % (i + 1, i + 1, i + 2))
        f.write("%d 15 2 2 2 1\n$EndElements\n" % (n_elements + 1))


def write_plate_mesh(path, n, side):
    """n x n quads on a square plate, physical surface 1 "plate"."""
    with open(path, "w") as f:
        f.write('$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 "plate"\n')
        f.write("$EndPhysicalNames\n$Nodes\n%d\n" % ((n + 1) ** 2))
        for j in range(n + 1):
            for i in range(n + 1):
                f.write("%d %.17g %.17g 0\n" % (j * (n + 1) + i + 1, side * i / n, side * j / n))
        f.write("$EndNodes\n$Elements\n%d\n" % (n * n))
        for j in range(n):
            for i in range(n):
                a = j * (n + 1) + i + 1
                f.write("%d 3 2 1 1 %d %d %d %d\n" % (j * n + i + 1, a, a + 1, a + n + 2, a + n + 1))
        f.write("$EndElements\n")


def bending_hz(beta_l, inertia):
    return beta_l ** 2 / (2 * math.pi * LENGTH ** 2) * math.sqrt(E * inertia / (RHO * AREA))


class Bindings(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="carbody_python_")
        write_line_mesh(os.path.join(cls.dir, "beam.msh"), 40, LENGTH)
        cls.beam = os.path.join(cls.dir, "beam.yaml")
        with open(cls.beam, "w") as f:
            f.write("mesh: beam.msh\nmaterials:\n  steel: {E: %g, nu: %g, rho: %g}\n" % (E, NU, RHO))
            f.write("beams:\n  - {group: beam, material: steel, area: %g, Iy: %g, Iz: %g, J: %g, "
                    "orientation: [0, 1, 0]}\n" % (AREA, IY, IZ, J))
            f.write("interface: [{group: start}]\nanalysis: {fmax: 10}\n")
        cls.spring = os.path.join(cls.dir, "spring.yaml")
        with open(cls.spring, "w") as f:
            f.write("point_masses:\n  - {name: box, position: [0, 0, 0], mass: 500, "
                    "inertia: [40, 50, 60, 0, 0, 0]}\n"
                    "springs:\n  - {name: mount, from: box, to: ground, "
                    "stiffness: [1e6, 2e6, 3e6, 4e4, 5e4, 6e4]}\nanalysis: {fmax: 100}\n")

    def test_load_and_inspect(self):
        model = carbody.load_model(self.beam)
        self.assertEqual(model.n_nodes, 41)
        self.assertEqual(list(model.node_ids[:3]), [1, 2, 3])
        np.testing.assert_allclose(model.coordinates[-1], [LENGTH, 0, 0])
        self.assertIn("beam", model.groups)
        self.assertIn("start", model.groups)
        mass = model.mass_properties()
        self.assertAlmostEqual(mass["mass"], RHO * AREA * LENGTH, delta=1e-9 * RHO * AREA * LENGTH)
        np.testing.assert_allclose(mass["center_of_mass"], [LENGTH / 2, 0, 0], atol=1e-12)
        self.assertEqual(model.fmax, 10.0)

    def test_free_free_beam_against_euler_bernoulli(self):
        model = carbody.load_model(self.beam)
        solution = carbody.solve(model, fmax=0.999 * bending_hz(7.85320462, IY))
        self.assertTrue(solution.ok, solution.message)
        cert = solution.certificate
        self.assertEqual(cert["status"], "ok")
        self.assertEqual(cert["sturm_count"], solution.n_modes)
        self.assertEqual(cert["rigid_modes_found"], 6)
        f = solution.frequencies
        # 6 rigid, then bending 1 in the soft plane (Iy), bending 1 in the stiff plane (Iz), ...
        self.assertLess(abs(f[:6]).max(), 1e-3)
        self.assertAlmostEqual(f[6], bending_hz(4.73004074, IY), delta=2e-3 * f[6])
        shapes = solution.shapes
        self.assertEqual(shapes.shape, (solution.n_modes, 41, 6))
        # Mass-normalised: phi^T M phi = 1 with the beam's consistent translational mass,
        # approximated here by the lumped mass of the nodes (error O(h^2)).
        lumped = np.full(41, RHO * AREA * LENGTH / 40)
        lumped[[0, -1]] /= 2
        uz = shapes[6, :, 2] if abs(shapes[6, :, 2]).max() > abs(shapes[6, :, 1]).max() else shapes[6, :, 1]
        self.assertAlmostEqual(float(np.sum(lumped * uz ** 2)), 1.0, delta=0.02)
        self.assertEqual(len(solution.labels), solution.n_modes)
        self.assertIn("vertical bending", solution.labels[6] + solution.labels[7])
        self.assertEqual(solution.shape_fractions.shape, (solution.n_modes, 8))
        self.assertEqual(len(carbody.shape_component_names()), 8)

    def test_request_options_are_the_clis(self):
        model = carbody.load_model(self.beam)
        capped = carbody.solve(model, max_modes=8)
        self.assertLessEqual(capped.n_modes, 8)
        self.assertTrue(capped.certificate["band_capped"] or capped.n_modes < 8)
        # The CLI with the same options gives the same frequencies (modes.csv).
        out = os.path.join(self.dir, "cli_capped")
        subprocess.run([CARBODY_BINARY, "solve", self.beam, "--max-modes", "8", "--out", out, "-q"],
                       check=False)
        with open(os.path.join(out, "modes.csv")) as f:
            rows = [line.split(",") for line in f.read().splitlines()[1:] if line]
        cli = np.array([float(r[1]) for r in rows])
        np.testing.assert_allclose(capped.frequencies, cli, rtol=1e-9, atol=1e-9)

    def test_change_parameters_and_solve_again(self):
        model = carbody.load_model(self.spring)
        m, k = 500.0, np.array([1e6, 2e6, 3e6, 4e4, 5e4, 6e4])
        inertia = np.array([40.0, 50.0, 60.0])
        expected = np.sort(np.sqrt(k / np.concatenate([[m] * 3, inertia])) / (2 * math.pi))
        first = carbody.solve(model)
        np.testing.assert_allclose(first.frequencies, expected, rtol=1e-9)
        # Effective mass: the mass itself in its translation mode, shapes 1/sqrt(m).
        self.assertAlmostEqual(first.effective_mass[:, 2].sum(), m, delta=1e-8 * m)
        z_mode = int(np.argmax(first.effective_mass[:, 2]))
        self.assertAlmostEqual(abs(first.shapes[z_mode, 0, 2]), 1 / math.sqrt(m), delta=1e-9)
        # Stiffer mount and heavier box, no file read.
        model.set_spring_stiffness("mount", k * 4)
        np.testing.assert_allclose(model.spring_stiffness("mount"), k * 4)
        model.set_point_mass("box", mass=2 * m)
        self.assertEqual(model.point_mass("box")["mass"], 2 * m)
        second = carbody.solve(model)
        expected2 = np.sort(np.sqrt(4 * k / np.concatenate([[2 * m] * 3, inertia])) / (2 * math.pi))
        np.testing.assert_allclose(second.frequencies, expected2, rtol=1e-9)
        # The first solution is untouched (a solve copies the model).
        np.testing.assert_allclose(first.frequencies, expected, rtol=1e-9)

    def test_shell_thickness_scales_plate_bending(self):
        write_plate_mesh(os.path.join(self.dir, "plate.msh"), 8, 10.0)
        path = os.path.join(self.dir, "plate.yaml")
        with open(path, "w") as f:
            f.write("mesh: plate.msh\nmaterials:\n  steel: {E: 2e11, nu: 0.3, rho: 8000}\n"
                    "shells:\n  - {group: plate, material: steel, thickness: 0.05}\n"
                    "analysis: {fmax: 5}\n")
        model = carbody.load_model(path)
        self.assertEqual(model.shell_thickness("plate"), 0.05)
        thin = carbody.solve(model)
        model.set_shell_thickness("plate", 0.025)
        thinner = carbody.solve(model, fmax=5)
        # Kirchhoff: f ~ t (NAFEMS FV12 is a t = 0.05 m plate of side 10 m); Mindlin shear makes
        # the thicker plate slightly softer.
        ratio = thin.frequencies[6:9] / thinner.frequencies[6:9]
        np.testing.assert_allclose(ratio, 2.0, rtol=0.01)

    def test_quality_reduce_dva(self):
        model = carbody.load_model(self.beam)
        report = carbody.quality(model)
        subprocess.run([CARBODY_BINARY, "quality", self.beam, "--out", os.path.join(self.dir, "q")],
                       capture_output=True, check=True)
        with open(os.path.join(self.dir, "q", "quality.json")) as f:
            self.assertEqual(report, json.load(f))
        fmax = 0.999 * bending_hz(7.85320462, IY)
        reduced = carbody.reduce(model, fmax=fmax, out=os.path.join(self.dir, "red"))
        self.assertEqual(reduced["status"], "ok", reduced["message"])
        self.assertTrue(os.path.exists(os.path.join(self.dir, "red", "beam.mbd")))
        normal = [f for f, kind in zip(reduced["frequencies"], reduced["kinds"]) if kind == "normal"]
        self.assertAlmostEqual(normal[0], bending_hz(4.73004074, IY), delta=2e-3 * normal[0])
        off = reduced["mass"] - np.diag(np.diag(reduced["mass"]))
        self.assertLess(abs(off).max(), 1e-10)
        vehicle = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "meshes",
                               "examples", "vehicle", "vehicle.yaml")
        result = carbody.dva(vehicle, out=os.path.join(self.dir, "dva"))
        self.assertEqual(result["exit_code"], 0)
        self.assertIsInstance(result["result"], dict)

    def test_errors_are_exceptions_with_the_clis_message(self):
        missing = os.path.join(self.dir, "nowhere.yaml")
        with self.assertRaises(carbody.InputError) as raised:
            carbody.load_model(missing)
        cli = subprocess.run([CARBODY_BINARY, "solve", missing], capture_output=True, text=True)
        self.assertEqual(cli.returncode, 2)
        self.assertEqual(cli.stderr.strip(), "carbody: error: " + str(raised.exception))
        self.assertTrue(issubclass(carbody.InputError, ValueError))
        model = carbody.load_model(self.spring)
        with self.assertRaises(carbody.InputError) as raised:
            model.set_spring_stiffness("nope", [1, 2, 3, 4, 5, 6])
        self.assertIn("nope", str(raised.exception))
        model.set_point_mass("box", mass=-1.0)
        with self.assertRaises(carbody.InputError):
            carbody.solve(model)

    def test_version(self):
        self.assertRegex(carbody.__version__, r"^\d+\.\d+\.\d+$")
        cli = subprocess.run([CARBODY_BINARY, "--version"], capture_output=True, text=True)
        self.assertEqual(cli.stdout.strip(),
                         "carbody %s (git %s)" % (carbody.__version__, carbody.git_revision))


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--carbody", required=True)
    args, rest = parser.parse_known_args()
    CARBODY_BINARY = args.carbody
    unittest.main(argv=[sys.argv[0]] + rest)
