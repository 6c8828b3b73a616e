# An empty channel with a parabolic inflow and an outflow (tests/validation/
# test_open_boundaries.cpp): plane Poiseuille flow, H = 0.1 m, L = 0.4 m,
# U_max = 0.15 m/s (mean 0.1 m/s), nu = 1e-3 m^2/s, Re = U H / nu = 10;
# dx = H / 20. The walls run along the buffers, 4 layers of dx beyond each face.
name: open_channel
particles:
  spacing: 0.005           # m
domain:
  min: [-0.03, -0.02]      # m
  max: [0.43, 0.12]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [0.4, 0.1]}
  walls:
    - {side: below, from: [-0.02, 0.0], to: [0.42, 0.0]}
    - {side: above, from: [-0.02, 0.1], to: [0.42, 0.1]}
  inflow: {side: left, from: [0.0, 0.0], to: [0.0, 0.1], profile: parabolic, speed: 0.15}
  outflow: {side: right, from: [0.4, 0.0], to: [0.4, 0.1]}
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 1.0           # Pa s (nu = 1e-3 m^2/s)
  reference_speed: 0.15    # m/s
  sound_speed: 3.0         # m/s, 20 x: the density varies by 0.5 % along the channel
time:
  end: 6.0                 # s, 1.5 flow-throughs at the mean speed
output:
  every: 1.0               # s
