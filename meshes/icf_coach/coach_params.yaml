# ICF coach car body: parameters of the default model (`carbody mesh coach`, generator in
# include/carbody/mesh/coach_generator.hpp). SI units: m, kg, N, Pa, Hz.
# Axes: x longitudinal, 0 at the body centre, +x towards the front end; y lateral, +y left; z up,
# 0 at the floor plane (top of the underframe). "mirrored" lists give |x| or |y|: each value is
# placed at ±value. Dimensions are public ICF data (approximate) or assumptions, marked below;
# sheet thicknesses, sections and nonstructural masses are calibrated assumptions (see README.md).
title: ICF coach car body (seed paper, Table 1), parametric shell-beam model

mesh:
  size: 0.20              # element size h [m] of the default model; --size overrides (0.02: 614k nodes, the paper's size)
  pad_half_width: 0.15    # half width of each mount's pad footprint (at least 1.01 h)
  msh_version: 4.1

body:
  length: 21.337          # over the end walls (ICF: 21,337 mm)
  width: 3.245            # over the side walls (ICF: 3,245 mm)
  cantrail_height: 2.30   # floor to the side-wall / roof junction (assumed)
  roof_height: 2.95       # floor to the roof crown (assumed; circular roof arc R = 2.35 m)
  pivot_x: 7.315          # bogie pivots at ±7.315 (bogie centres 14,630 mm apart)

side_walls:
  windows: {count: 10, pitch: 1.463, width: 1.05, sill: 0.80, top: 1.55}   # centred on x = 0 (assumed)
  extra_windows: {x: [8.40], width: 0.60}     # lavatory windows, mirrored (assumed)
  doors: {end_distance: 0.45, width: 0.80, height: 1.95}   # entrance doors near both ends, both sides

end_walls:
  door: {width: 0.80, height: 1.95}   # gangway door, centred
  posts_y: [1.00]                     # end-wall posts besides the door posts, mirrored

frames:
  at_window_piers: true   # ring frame (pillars + carline + cross bearer) at each of the 11 window piers
  extra_x: [9.05]         # mirrored: between the lavatory window and the door

underframe:
  cross_bearers_at_window_centres: true
  extra_cross_bearers_x: [7.75, 8.40, 9.8185]   # mirrored
  floor_lines_y: [0.40]   # mirrored longitudinal floor lines (gangway door edges); the side-bearer
                          # lines y = ±secondary_suspension.lateral_half_spacing are added

material: {E: 2.1e11, nu: 0.3, rho: 7850}   # steel (IRSM-41 corten)

# Shell regions: thickness t_m = membrane-equivalent steel sheet; bending_thickness t_b (optional)
# = steel plate of the same bending stiffness (equivalent isotropic plate); nonstructural_mass:
# smeared interior (floor covering, seats, panelling, insulation, glazing) [kg/m²]. Calibrated
# (README.md): the side walls are the shear webs of the body, their t_m = 2.5 mm stands for the
# 2 mm sheet with doublers and the inner panelling; the floor is the trough floor with its flooring
# (12 mm steel-equivalent in bending); interior mass 108.6/30/25/30 kg/m² plus 120 kg/m on each sole
# bar (berths, seats and ducts carried at the wall base) brings the body to the paper's 37,960 kg.
shells:
  floor:      {thickness: 0.0030, bending_thickness: 0.012, nonstructural_mass: 108.6}
  side_walls: {thickness: 0.0025, bending_thickness: 0.0035, nonstructural_mass: 30}
  roof:       {thickness: 0.0020, nonstructural_mass: 25}
  end_walls:  {thickness: 0.0020, bending_thickness: 0.0035, nonstructural_mass: 30}

# Beam sections (steel). Iy bends out of the plane of the panel the member stiffens (underframe
# members: vertically), Iz in that plane; J torsion constant; nonstructural_mass [kg/m]. The beams
# lie on the sheet's mid-surface, so Iy includes the stiffener's eccentricity over the sheet (e.g.
# cross bearers: 250 mm pressed channels with the floor, pillars and carlines: hat sections).
beams:
  sole_bars:         {area: 3.4e-3, Iy: 1.9e-5, Iz: 2.5e-6, J: 7.0e-8, nonstructural_mass: 120}
  centre_sill:       {area: 4.0e-3, Iy: 2.5e-5, Iz: 8.0e-6, J: 2.0e-7}
  cross_bearers:     {area: 2.6e-3, Iy: 3.6e-5, Iz: 5.0e-7, J: 3.0e-8}
  body_bolsters:     {area: 8.0e-3, Iy: 1.2e-4, Iz: 4.0e-5, J: 8.0e-5}
  headstocks:        {area: 6.0e-3, Iy: 5.0e-5, Iz: 2.0e-5, J: 2.0e-5}
  equipment_bearers: {area: 1.0e-3, Iy: 2.5e-6, Iz: 3.0e-7, J: 2.0e-8}
  pillars:           {area: 1.0e-3, Iy: 2.0e-6, Iz: 3.0e-7, J: 2.0e-7}
  door_posts:        {area: 2.0e-3, Iy: 3.0e-6, Iz: 4.0e-6, J: 5.0e-7}
  window_frames:     {area: 3.0e-4, Iy: 1.0e-7, Iz: 5.0e-8, J: 2.0e-8}
  corner_posts:      {area: 1.5e-3, Iy: 2.0e-6, Iz: 2.0e-6, J: 1.0e-6}
  waist_rails:       {area: 6.0e-4, Iy: 3.0e-7, Iz: 3.0e-7, J: 1.0e-7}
  lintels:           {area: 5.0e-4, Iy: 2.0e-7, Iz: 2.0e-7, J: 1.0e-7}
  door_headers:      {area: 8.0e-4, Iy: 5.0e-7, Iz: 5.0e-7, J: 2.0e-7}
  cantrails:         {area: 2.0e-3, Iy: 2.0e-6, Iz: 3.0e-6, J: 5.0e-7}
  carlines:          {area: 7.0e-4, Iy: 1.2e-6, Iz: 2.0e-7, J: 5.0e-8}
  end_carlines:      {area: 8.0e-4, Iy: 8.0e-7, Iz: 4.0e-7, J: 1.0e-7}
  end_posts:         {area: 8.0e-4, Iy: 8.0e-7, Iz: 4.0e-7, J: 2.0e-7}
  end_rails:         {area: 8.0e-4, Iy: 8.0e-7, Iz: 4.0e-7, J: 2.0e-7}
  end_door_headers:  {area: 8.0e-4, Iy: 8.0e-7, Iz: 4.0e-7, J: 2.0e-7}

# Underframe equipment of the seed paper (§6.2, Fig. 10: 0.16–4.15 t; the paper gives no table, so
# masses, positions, sizes and mounts are assumptions; total 9,460 kg). Each item: point mass at `cg`
# with the inertia of a uniform box `box` = [lx, ly, lz] (I_xx = m (ly² + lz²)/12, ...); four mounts
# at mount_x × mount_y, height mount_z, on cross bearers (the heavy E3 and E5 hang from brackets
# near the sole bars, y = ±1.10: a 3.2 m cross bearer cannot carry 2–4 t at mid-span); vertical
# stiffness per mount k_z = m (2π f)²/4 from suspension_frequency_hz (the bounce frequency on a
# rigid body), k_y = lateral_ratio k_z, k_x = longitudinal_ratio k_z (both 0.7 unless given: rubber
# mounts, shear/compression). Initial location and mounts ("initial design" of Table 1): stiff
# rubber pads, 25–35 Hz, above the body bending, so that the items act mostly as mass; the paper's
# DVA tuning lowers them below the bending frequency (carbody dva).
# Resulting values (see coach.yaml):
#   E1 waste discharge unit I      600 kg  I = [    58,     68,     90] kg·m²  f = 28 Hz  k_z =  4.64 MN/m per mount
#   E2 battery box                1200 kg  I = [   100,    232,    260] kg·m²  f = 30 Hz  k_z = 10.66 MN/m per mount
#   E3 transformer                4150 kg  I = [   719,    899,   1176] kg·m²  f = 25 Hz  k_z = 25.60 MN/m per mount
#   E4 braking unit                450 kg  I = [    23,     63,     67] kg·m²  f = 30 Hz  k_z =  4.00 MN/m per mount
#   E5 water tank                 2300 kg  I = [   470,    470,    751] kg·m²  f = 28 Hz  k_z = 17.80 MN/m per mount
#   E6 pump                        160 kg  I = [     7,      8,      8] kg·m²  f = 35 Hz  k_z =  1.93 MN/m per mount
#   E7 waste discharge unit II     600 kg  I = [    58,     68,     90] kg·m²  f = 28 Hz  k_z =  4.64 MN/m per mount
equipment:
  - {name: E1, description: waste discharge unit I, mass: 600, cg: [-8.725, 0.55, -0.45], box: [1.0, 0.9, 0.6],
     mount_x: [-9.05, -8.40], mount_y: [0.10, 1.00], mount_z: -0.10, suspension_frequency_hz: 28}
  - {name: E2, description: battery box, mass: 1200, cg: [-4.389, -0.85, -0.40], box: [1.4, 0.8, 0.6],
     mount_x: [-5.1205, -3.6575], mount_y: [-1.25, -0.45], mount_z: -0.10, suspension_frequency_hz: 30}
  - {name: E3, description: transformer, mass: 4150, cg: [-1.463, 0.0, -0.50], box: [1.4, 1.2, 0.8],
     mount_x: [-2.1945, -0.7315], mount_y: [-1.10, 1.10], mount_z: -0.10, suspension_frequency_hz: 25}
  - {name: E4, description: braking unit, mass: 450, cg: [4.389, 0.85, -0.35], box: [1.2, 0.6, 0.5],
     mount_x: [3.6575, 5.1205], mount_y: [0.55, 1.15], mount_z: -0.10, suspension_frequency_hz: 30}
  - {name: E5, description: water tank, mass: 2300, cg: [1.463, 0.0, -0.45], box: [1.4, 1.4, 0.7],
     mount_x: [0.7315, 2.1945], mount_y: [-1.10, 1.10], mount_z: -0.10, suspension_frequency_hz: 28}
  - {name: E6, description: pump, mass: 160, cg: [4.023, -0.85, -0.35], box: [0.6, 0.5, 0.5],
     mount_x: [3.6575, 4.389], mount_y: [-1.05, -0.65], mount_z: -0.10, suspension_frequency_hz: 35}
  - {name: E7, description: waste discharge unit II, mass: 600, cg: [8.725, -0.55, -0.45], box: [1.0, 0.9, 0.6],
     mount_x: [8.40, 9.05], mount_y: [-1.00, -0.10], mount_z: -0.10, suspension_frequency_hz: 28}

# coach_suspended.yaml: one spring nest per side and bogie to ground at x = ±pivot_x,
# y = ±lateral_half_spacing. The paper prints k_c = 35 MN/m (Eq. 2, per side), ≈100× an ICF
# secondary coil nest: with it the body would bounce at ≈9.6 Hz, inside the flexible band. Used
# here: 0.35 MN/m (body bounce ≈0.96 Hz, typical of ICF coaches).
secondary_suspension:
  lateral_half_spacing: 1.00   # [m] (assumed)
  k_vertical: 0.35e6           # per side and bogie [N/m]
  k_lateral: 0.20e6            # [N/m] (assumed: coil shear + swing links)
  k_longitudinal: 1.0e6        # [N/m] (assumed: centre pivot and anchor links)

analysis: {fmax: 25.0, max_modes: 300}
