# A current over a 3D seabed with a mound, from a log-law inflow to an
# outflow (tests/case_3d/test_seabed_3d.cpp): the seabed from the height map
# open_current_3d_bed.csv (a lateral ridge 0.02 m high across the whole
# channel, sin^2(pi y / 0.2 m), and a mound 0.04 m high at (0.2, 0.1)), the
# log law u*/kappa ln(z/z0) measured from the bed under each buffer particle,
# and none below it; the lid moves at the log law's speed at its height.
# Channel 0.4 m x 0.2 m (periodic across y) x 0.2 m, dx = 20 mm.
name: open_current_3d
dimensions: 3
particles:
  spacing: 0.02            # m
domain:
  min: [-0.1, 0.0, -0.08]  # m
  max: [0.5, 0.2, 0.28]
  periodic: [false, true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [0.4, 0.2, 0.2]}
  seabed: {file: open_current_3d_bed.csv}
  walls:
    - {side: above, from: [-0.1, 0.0, 0.2], to: [0.5, 0.2, 0.2], velocity: [0.0646, 0.0, 0.0]}
  inflow: {side: left, from: [0.0, 0.0, 0.0], to: [0.0, 0.2, 0.2], profile: log_law,
           friction_velocity: 0.005, roughness_length: 0.001}
  outflow: {side: right, from: [0.4, 0.0, 0.0], to: [0.4, 0.2, 0.2]}
fluid:
  density: 1025.0          # kg/m^3
  viscosity: 2.5625        # Pa s: eddy viscosity nu = 2.5e-3 m^2/s
  reference_speed: 0.1     # m/s
  sound_speed_factor: 10   # c = 1 m/s
  background_pressure: 50.0  # Pa
time:
  end: 4.0                 # s
output:
  every: 1.0               # s
