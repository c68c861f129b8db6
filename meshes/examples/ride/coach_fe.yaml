# Ride model with the car body taken from the reduced FE basis of the default coach (FE route).
# Make the basis first (from the repository root; 19 s):
#   build/carbody reduce meshes/icf_coach/coach_suspended.yaml --out reduce_coach --output node:435,node:135,node:735
# (the secondary springs of coach_suspended.yaml become the interface, the floor nodes at x = 0 and
# above the bolsters x = -/+7.315 m are output points), then
#   build/carbody ride meshes/examples/ride/coach_fe.yaml --out ride_coach --speeds 110:180:10
# Bogies and suspensions: the Manchester benchmark values (docs/reference/RIDE.md) with the coach's bogie distance and
# an ICF wheelbase of 2.896 m (assumed); secondary 0.35 MN/m per side as in coach_suspended.yaml.
carbody: {length: 21.337, reduced_basis: ../../../reduce_coach/coach_suspended.json, x_centre: 0.0}
bogies: {mass: 2615, pitch_inertia: 1476, half_distance: 7.315, half_wheelbase: 1.448}
primary: {stiffness: 1.2e6, damping: 4.0e3}
secondary: {stiffness: 0.35e6, damping: 20.0e3}
track: {spectrum: german_low, speed_kmh: 160}
