# Ride study, optimised layout (seed paper §6.3 conclusions): as initial.yaml, but the heavy
# items E2, E3, E5 moved close to the car-body centre and each tuned below the 10 Hz bending frequency
# by Eq. 47 with Den Hartog damping. f_opt and zeta_opt are those `carbody dva optimised.yaml` prints
# for these positions (E2 mu = 0.046, E3 mu = 0.189, E5 mu = 0.101). Light items unchanged.
carbody: {length: 25.0, mass: 32000, pitch_inertia: 1.97e6, bending_frequency_hz: 10.0, damping_ratio: 0.02}
bogies: {mass: 2615, pitch_inertia: 1476, half_distance: 9.5, half_wheelbase: 1.28}
primary: {stiffness: 1.2e6, damping: 4.0e3}      # per axle box side
secondary: {stiffness: 0.43e6, damping: 20.0e3}  # per bogie side
track: {spectrum: german_low, speed_kmh: 160}
equipment:
  - {name: E1, mass: 600,  position: 2.5,  suspension_frequency_hz: 15.0,  damping_ratio: 0.05}   # waste discharge unit I
  - {name: E2, mass: 1200, position: 10.5, suspension_frequency_hz: 9.564, damping_ratio: 0.122}  # battery box
  - {name: E3, mass: 4150, position: 12.0, suspension_frequency_hz: 8.408, damping_ratio: 0.206}  # transformer
  - {name: E4, mass: 450,  position: 19.0, suspension_frequency_hz: 15.0,  damping_ratio: 0.05}   # braking unit
  - {name: E5, mass: 2300, position: 13.5, suspension_frequency_hz: 9.080, damping_ratio: 0.169}  # water tank
  - {name: E6, mass: 160,  position: 21.0, suspension_frequency_hz: 15.0,  damping_ratio: 0.05}   # pump
  - {name: E7, mass: 600,  position: 22.5, suspension_frequency_hz: 15.0,  damping_ratio: 0.05}   # waste discharge unit II
