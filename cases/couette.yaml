# Couette flow: bottom plate at rest, top plate moving at 1.25e-5 m/s, the
# paper's Table 3 (after Morris et al. 1997). Plates 1 mm apart, periodic in x,
# three layers of dynamic boundary particles on each plate; the plates' faces
# lie at y = 0 and y = 1 mm, half a spacing beyond the outer fluid layers.
name: couette
particles:
  spacing: 5.0e-5          # m, 20 particles across
  smoothing_ratio: 1.3
domain:
  min: [0.0, -0.0005]
  max: [0.001, 0.0015]
  periodic: [true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [0.001, 0.001]}
  walls:
    - {side: below, from: [0.0, 0.0], to: [0.001, 0.0], layers: 3}
    - {side: above, from: [0.0, 0.001], to: [0.001, 0.001], layers: 3, velocity: [1.25e-5, 0.0]}
fluid:
  density: 1000.0
  viscosity: 1.0e-3
  reference_speed: 1.25e-5 # m/s, the plate speed V0
  sound_speed: 1.25e-3     # m/s, 100 x V0 (Table 3)
time:
  end: 1.0
output:
  every: 0.0225
