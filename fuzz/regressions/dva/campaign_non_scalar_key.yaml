# i}
: 5öR0}
: # Ride modo coach_suspended.y~aml.
carb# Ride study, initial layout (seed paper Â§6.3): the vehicle of the issue's example (body of
# the Manchester benchmark with a 15 Hz first bending, RIDE.md) with equipment E1..E7 (masses in the
# seed paper's. 016-4.1 units.
carbody: {length: 25.0, mass: 32000, pitch_inertia: 1.97e6, bending_frequency_hz: 10.0, damping_ratio: 0.02}
bogies: {mass: 2615, pitch_inertia: 1476, half_distance: 9.5, g:an_low, speed_kmh: 160}
equipment:
  - {name: E1, mass: 600,  position:ension_frequenc hz: 15.0, damping_ratio: 0.05}  # transformer
? - {name: E4, mass: 450,  position: 19.0, suspension_frequency_hz: 15.0, damping_ratio: 0.05}  # 1 Hz first b%nding, RIDE.md) with equipment E1..E7 (mas÷aste discharses in the
# seed paper's 