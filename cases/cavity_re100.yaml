# Lid-driven cavity at Re = 100, the small case of the cavity validation (the
# paper's Section 3.3 runs Re = 1000 and 10000; Ghia et al. 1982 tabulate Re =
# 100 too). A 1 m square, lid at 1 m/s, rho = 1000, h = 1.3 dx, three layers of
# dynamic boundary particles on every wall. Re = U L / nu with nu = 0.01 m^2/s.
# Resolution 50 x 50 (dx = 0.02 m). The speed of sound is 10 m/s, not the
# paper's 100 m/s: Mach 0.1 keeps density variations near 1 % and makes the
# time step 10 times longer, so the case reaches its steady state (t = 15 s,
# 15 lid passes) in under two minutes on two cores; for the tests.
name: cavity_re100
particles:
  spacing: 0.02            # m, 50 particles across
  smoothing_ratio: 1.3
domain:
  min: [-0.1, -0.1]        # m
  max: [1.1, 1.1]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [1.0, 1.0]}
  walls:
    - {side: below, from: [0.0, 0.0], to: [1.0, 0.0], layers: 3, extend_ends: true}
    - {side: left, from: [0.0, 0.0], to: [0.0, 1.0], layers: 3}
    - {side: right, from: [1.0, 0.0], to: [1.0, 1.0], layers: 3}
    - {side: above, from: [0.0, 1.0], to: [1.0, 1.0], layers: 3, extend_ends: true, velocity: [1.0, 0.0]}
numerics:
  # No particle shifting: with the paper's A = 2 the Re = 100 vortex came out
  # 30 % weak (max deviation from Ghia 0.18 of the lid speed, 0.03 without;
  # docs/numerics.md). The cavity's particles stay well ordered without it.
  shifting:
    coefficient: 0
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 10.0          # Pa s: nu = 0.01 m^2/s, Re = 100
  reference_speed: 1.0     # m/s, the lid
  sound_speed: 10.0        # m/s (Mach 0.1)
time:
  end: 15.0                # s
output:
  every: 1.0
