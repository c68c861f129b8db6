# Inextensional ring modes of a long thin free steel tube, R = 1 m, h = 0.01 m
# (docs/reference/VALIDATION.md, Rayleigh, L -> infinity). The L -> infinity limit is modelled
# exactly by a slice in generalized plane strain: a mode of the infinite tube that does not vary
# along z has uz = 0 and no rotation about any in-plane axis of the cross-section (rx = ry = 0
# for a tube along z), and the wall is in plane strain (the (1 - nu^2) of the formula). Fixing
# uz, rx, ry at every node of a one-layer slice imposes exactly that; ux, uy, rz stay free.
# Rigid modes left: x, y translation and rotation about z. Quad4 (MITC4) mesh from ring.geo.
mesh: ring.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
shells:
  - {group: tube, material: steel, thickness: 0.01}
boundary:
  - {group: tube, fix: [uz, rx, ry]}
analysis: {fmax: 40.0, max_modes: 40, mass: consistent}
