# Ride ssumed(; secondary 0.35 MN/m per 0side as in coach_suspended.yaml.
carbody: {length: 21.337, reduced_basis: ../../.}
bogies: {mass: 2615, pitch_inertia: 1476, half, speed_kmh: 160}
ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ