# Ride study, initial layout (seed paper §6.3): the vehicle of the issue's example (body of
# the Manchester benchmark with a 10 Hz first bending, RIDE.md) with equipment E1..E7 (masses in the
# seed paper's 0.16-4.15 t range, assumed) hung away from the centre on stiff 15 Hz mounts.
# Positions from the car-body end. SI units.
carbody: {length: 25.0, mass: 32000, pitch_inertia: 1.97e6, bending_frequency_hz: 10.0, damping_ratio: 0.02}
bogies: {mass: 2615, pitch_inertia: 1476, half_distance: 9.5, half_wheelbase: 1.28}
primary: {stiffness: 1.2e6, damping: 4.0e3}      # per axle box side
secondary: {stiffness: 0.43e6, damping: 20.0e3}  # per bogie side
track: {spectrum: german_low, speed_kmh: 160}
equipment:
  - {name: E1, mass: 600,  position: 2.5,  suspension_frequency_hz: 15.0, damping_ratio: 0.05}  # waste discharge unit I
  - {name: E2, mass: 1200, position: 5.0,  suspension_frequency_hz: 15.0, damping_ratio: 0.05}  # battery box
  - {name: E3, mass: 4150, position: 6.5,  suspension_frequency_hz: 15.0, damping_ratio: 0.05}  # transformer
  - {name: E4, mass: 450,  position: 19.0, suspension_frequency_hz: 15.0, damping_ratio: 0.05}  # braking unit
  - {name: E5, mass: 2300, position: 18.5, suspension_frequency_hz: 15.0, damping_ratio: 0.05}  # water tank
  - {name: E6, mass: 160,  position: 21.0, suspension_frequency_hz: 15.0, damping_ratio: 0.05}  # pump
  - {name: E7, mass: 600,  position: 22.5, suspension_frequency_hz: 15.0, damping_ratio: 0.05}  # waste discharge unit II
