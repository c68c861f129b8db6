# Free-free thin-walled steel tube built from shells, against Euler-Bernoulli beam theory
# (docs/reference/VALIDATION.md): mid-surface radius R = 0.05 m, wall h = 0.0025 m
# (R/h = 20), length L = 10 m (L/R = 200). Quad4 (MITC4) mesh from tube.geo, no supports.
mesh: tube.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
shells:
  - {group: tube, material: steel, thickness: 0.0025}
# shift_fraction 1.0 (sigma = -(2 pi fmax)^2): with the default 0.1 the 64-around mesh (49k DOFs) does
# not converge its six rigid modes (Spectra, 3 attempts); the Sturm count certifies either way.
analysis: {fmax: 20.0, max_modes: 40, mass: consistent, shift_fraction: 1.0}
