# Free-free thin-walled steel tube of ../shell_tube_beam (R = 0.05 m, h = 0.0025 m, L = 10 m) on a
# twisted mesh: the mesh lines make two turns over L, so every quad is warped (warp angle 45°, 23°,
# 11°, 5.7° at n = 8, 16, 32, 64) and skewed. No supports: exactly 6 rigid modes must remain.
# Reference: Euler-Bernoulli beam (docs/reference/VALIDATION.md). Quad4 (MITC4) mesh from tube.geo.
mesh: tube.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
shells:
  - {group: tube, material: steel, thickness: 0.0025}
# shift_fraction 1.0 (sigma = -(2 pi fmax)^2): with the default 0.1 the 64-around mesh (49k DOFs) does not
# converge its six rigid modes (Spectra, 3 attempts); the Sturm count certifies either way.
analysis: {fmax: 20.0, max_modes: 40, mass: consistent, shift_fraction: 1.0}
