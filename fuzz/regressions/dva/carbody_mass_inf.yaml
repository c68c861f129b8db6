# Example vehicle file for `carbody dva` (SI units). See README.md next to this file.
# Illustrative ICF-like coach: the seed paper names the items E1..E7 and gives only their mass range
# (0.16-4.15 t, Fig. 10); the masses, positions and mounts below are assumptions, not paper data.
carbody:
  length: 21.3                 # m (ICF body length, public data)
  mass: .inf
  bending_frequency_hz: 12.5   # bare-body first vertical bending (or give EI in N*m^2)
  damping_ratio: 0.02          # of bending 1 (Kelvin-Voigt: higher modes proportionally more)
equipment:                     # position: from the car-body end (x = 0), as in the paper
  - {name: E1, mass: 350,  position: 3.2,   suspension_frequency_hz: 10.0, damping_ratio: 0.08}  # waste discharge unit I
  - {name: E2, mass: 1200, position: 7.0,   suspension_frequency_hz: 11.0, damping_ratio: 0.08}  # battery box
  - {name: E3, mass: 4150, position: 10.65, suspension_frequency_hz: 11.5, damping_ratio: 0.10}  # transformer
  - {name: E4, mass: 600,  position: 13.5,  suspension_frequency_hz: 12.0, damping_ratio: 0.08}  # braking unit
  - {name: E5, mass: 2400, position: 15.8,  suspension_frequency_hz: 10.5, damping_ratio: 0.10}  # water tank
  - {name: E6, mass: 160,  position: 17.5,  rigid: true}                                        # pump
  - {name: E7, mass: 350,  position: 18.2,  suspension_frequency_hz: 10.0, damping_ratio: 0.08, mounts: 4}  # waste discharge unit II
