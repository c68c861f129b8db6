# Calibration of the default coach (meshes/icf_coach/coach.yaml) to the seed paper's Table 1.
# Stiffness parameters only (shell E per panel group, beam section scale): the mass stays the
# paper's 37,960 kg. Targets: the Table 1 modes that carbody's labeller names.
# Run: build/carbody update meshes/icf_coach/coach.yaml --targets meshes/icf_coach/table1_targets.yaml --out DIR
# The closest fit and the sensitivities that bound it: validation/README.md, "Table 1 of the seed paper".
parameters:
  - {name: side_wall_E, kind: shell_E, target: "side_wall_*", lower: 6.0e10, upper: 2.6e11}
  - {name: roof_E, kind: shell_E, target: roof, lower: 1.0e11, upper: 4.2e11}
  - {name: floor_E, kind: shell_E, target: floor, lower: 1.3e10, upper: 5.3e10}
  - {name: end_wall_E, kind: shell_E, target: "end_wall_*", lower: 4.5e10, upper: 1.8e11}
  - {name: pillars, kind: beam_section_scale, target: pillars, lower: 0.5, upper: 3}
  - {name: sole_bars, kind: beam_section_scale, target: sole_bars, lower: 0.5, upper: 2}
targets:
  - {label: diagonal distortion, frequency_hz: 8.79}
  - {label: 1st vertical bending, frequency_hz: 12.14}
  - {label: breathing, frequency_hz: 14.25}
  - {label: 1st lateral bending, frequency_hz: 16.87}
  - {label: 1st torsion, frequency_hz: 19.87}
max_iterations: 5
