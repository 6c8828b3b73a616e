# Couette flow in 3D: cases/couette.yaml (the paper's Table 3) with the
# plates as 3D walls. Bottom plate at rest, top plate moving at 1.25e-5 m/s
# along x, 1 mm apart (10 particles across, tests-sized), periodic in x and
# in the lateral y over 8 spacings (at least the 6h a periodic axis needs);
# three layers of boundary particles on each plate. 1 024 particles, about
# 480 steps to the steady state at t = 1 s (L^2 / nu = 1 s).
name: couette_3d
dimensions: 3
particles:
  spacing: 1.0e-4          # m, 10 particles across
  smoothing_ratio: 1.3
domain:
  min: [0.0, 0.0, -0.0005]
  max: [0.0008, 0.0008, 0.0015]
  periodic: [true, true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [0.0008, 0.0008, 0.001]}
  walls:
    - {side: below, from: [0.0, 0.0, 0.0], to: [0.0008, 0.0008, 0.0], layers: 3}
    - {side: above, from: [0.0, 0.0, 0.001], to: [0.0008, 0.0008, 0.001], layers: 3, velocity: [1.25e-5, 0.0, 0.0]}
fluid:
  density: 1000.0
  viscosity: 1.0e-3
  reference_speed: 1.25e-5 # m/s, the plate speed V0
  sound_speed: 1.25e-3     # m/s, 100 x V0 (Table 3)
time:
  end: 1.0
output:
  every: 0.25
