# NAFEMS FV32: cantilevered tapered membrane, plane stress, h = 0.05 m, NAFEMS steel
# (NAFEMS R0015, 1987; docs/reference/VALIDATION.md). Quad4 (MITC4) mesh from membrane.geo.
# In-plane only: uz, rx, ry fixed at every node, which removes the plate part entirely.
# Drilling rz: free in the interior, where it is a DOF of the element's Allman membrane field (edge
# normal displacement (l/8)(rz_j - rz_i)); fixed on the clamped root together with ux, uy, because
# only then does that edge field vanish along the whole root edge (with rz free there, the root
# bulges between nodes and mode 1 converges from below: -1.07 %, -0.35 %, -0.12 % at n = 8, 16, 32).
# rz = 0 at the root is not the true in-plane rotation there ((1/2) dv/dx), but rz is tied to that
# rotation only by the weak drilling penalty (1e-3 G, shell_drilling.hpp); the frequencies then
# converge to the NAFEMS values (quads, n = 32: all within 0.13 %, modes 2-6 from above).
mesh: membrane.msh
materials:
  nafems_steel: {E: 2.0e11, nu: 0.3, rho: 8000}
shells:
  - {group: membrane, material: nafems_steel, thickness: 0.05}
boundary:
  - {group: membrane, fix: [uz, rx, ry]}
  - {group: root, fix: [ux, uy, rz]}
analysis: {fmax: 450.0, max_modes: 40, mass: consistent}
