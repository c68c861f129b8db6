mesh: beam.msh
materials:
  steel: {E: 2.1e11, nu: 0.3, rho: 7850}
beams:
  - {group: beam, material: steel, area: 0.006, Iy: 1.8e-6, Iz: 5e-6, J: 2.5e-6, orientation: [0, 1, 0]}
point_masses:
  - {name: box, position: [1e300, 0, 0], mass: 100}
