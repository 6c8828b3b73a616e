# A square duct with an inflow of the duct profile and an outflow (tests/
# case_3d/test_open_boundaries_3d.cpp): W = H = 0.1 m across, L = 0.2 m
# between the faces, U_max = 0.15 m/s at the inflow's middle (mean 4/9 of
# it), nu = 1e-3 m^2/s, Re = U_mean H / nu = 6.7; dx = H / 10. The viscous
# pressure drop, about 40 Pa, is 0.4 % of rho0 c^2: the density varies by
# that much along the duct. The walls run
# along the buffers, 4 layers of dx beyond each face; 3 wall layers cover the
# kernel support 2.6 dx.
name: open_duct_3d
dimensions: 3
particles:
  spacing: 0.01            # m
domain:
  min: [-0.05, -0.03, -0.03]   # m
  max: [0.25, 0.13, 0.13]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [0.2, 0.1, 0.1]}
  walls:
    - {side: below, from: [-0.04, -0.03, 0.0], to: [0.24, 0.13, 0.0], layers: 3}
    - {side: above, from: [-0.04, -0.03, 0.1], to: [0.24, 0.13, 0.1], layers: 3}
    - {side: front, from: [-0.04, 0.0, 0.0], to: [0.24, 0.0, 0.1], layers: 3}
    - {side: back, from: [-0.04, 0.1, 0.0], to: [0.24, 0.1, 0.1], layers: 3}
  inflow: {side: left, from: [0.0, 0.0, 0.0], to: [0.0, 0.1, 0.1], profile: duct, speed: 0.15}
  outflow: {side: right, from: [0.2, 0.0, 0.0], to: [0.2, 0.1, 0.1]}
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 1.0           # Pa s (nu = 1e-3 m^2/s)
  reference_speed: 0.15    # m/s
  sound_speed: 3.0         # m/s, 20 x
time:
  end: 3.0                 # s, one flow-through at the mean speed
output:
  every: 0.5               # s
