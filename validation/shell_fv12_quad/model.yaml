# NAFEMS FV12: free thin square plate 10 × 10 × 0.05 m, NAFEMS steel, no supports
# (NAFEMS R0015, 1987; docs/reference/VALIDATION.md). Quad4 (MITC4) mesh from plate.geo.
mesh: plate.msh
materials:
  nafems_steel: {E: 2.0e11, nu: 0.3, rho: 8000}
shells:
  - {group: plate, material: nafems_steel, thickness: 0.05}
analysis: {fmax: 9.0, max_modes: 40, mass: consistent}
