# Simply supported thin square plate 10 × 10 × 0.05 m, NAFEMS steel (docs/reference/VALIDATION.md).
# w = 0 on all edges with the "hard" support (the rotation about the edge, i.e. the slope along the
# edge, is zero as w is). In-plane DOFs and drilling suppressed at every node, as the reference states.
# Quad4 (MITC4) mesh from plate.geo.
mesh: plate.msh
materials:
  nafems_steel: {E: 2.0e11, nu: 0.3, rho: 8000}
shells:
  - {group: plate, material: nafems_steel, thickness: 0.05}
boundary:
  - {group: plate, fix: [ux, uy, rz]}          # membrane and drilling out (analytic case: bending only)
  - {group: edges_x0_x10, fix: [uz, rx]}       # w = 0 along y, so the slope w,y (rotation rx) is 0 too
  - {group: edges_y0_y10, fix: [uz, ry]}       # w = 0 along x, so the slope w,x (rotation ry) is 0 too
analysis: {fmax: 20.0, max_modes: 40, mass: consistent}
