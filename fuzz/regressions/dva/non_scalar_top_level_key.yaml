carbody: {length: 25.0, mass: 32000, pitch_inertia: 1.97e6, bending_frequency_hz: 10.0, damping_ratio: 0.02}
? [a, b]
: 1
