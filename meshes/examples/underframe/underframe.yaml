# Bundled example (a smaller model beside the coach): a bare 21 m ladder-frame underframe
# of beams, free-free, with one equipment item (a 2 t transformer) hung below its centre on a
# 6-DOF mount whose upper end is an RBE3 reference node averaging four pads on the sole bars.
# SI units. Sections are plausible rolled-steel values, not a calibrated car body.
mesh: underframe.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
beams:
  # Sole bars along x: orientation y, so Iy bends vertically (x–z) and Iz laterally (x–y).
  # nonstructural_mass stands for floor and fittings carried by the frame [kg/m].
  - {group: sole_bars, material: steel, area: 3.9e-3, Iy: 3.8e-5, Iz: 2.2e-6, J: 1.0e-7,
     orientation: [0, 1, 0], nonstructural_mass: 150}
  # Cross bearers along y: orientation x, so Iy bends vertically.
  - {group: cross_bearers, material: steel, area: 2.0e-3, Iy: 1.0e-5, Iz: 6.0e-7, J: 5.0e-8,
     orientation: [1, 0, 0]}
point_masses:
  - {name: E3, position: [10.5, 0, -0.5], mass: 2000, inertia: [300, 250, 350, 0, 0, 0]}
springs:
  # Vertical stiffness for an 8 Hz suspension frequency: k = m (2π·8)² = 5.05e6 N/m.
  - {name: E3_mount, from: E3, to: e3_mount, stiffness: [3.0e6, 3.0e6, 5.05e6, 1.0e5, 1.0e5, 1.0e5]}
rigid_links:
  - {type: rbe3, name: E3_pads, reference: e3_mount, group: e3_pads}
analysis:
  fmax: 25.0
  max_modes: 300
