# Schaefer & Turek (1996), benchmark 3D-1Z: steady flow past a cylinder across
# a square channel at Re = U_mean D / nu = 20 (docs/cylinder.md). Channel
# 2.5 m long, H = 0.41 m square, no-slip walls on its four sides; the
# cylinder D = 0.1 m stands from the floor to the lid (its axis along z, up)
# at x = 0.5 m, y = 0.2 m (slightly off the middle, so that it has a lift).
# rho = 1, nu = 1e-3, the duct inflow 16 U_max y z (H - y)(H - z) / H^4 with
# U_max = 0.45 m/s (U_mean = 4/9 U_max = 0.2 m/s), a non-reflecting outflow.
# scripts/cylinder.py gives c_D = 2 F_x / (rho U_mean^2 D H), c_L (from F_y)
# and dp = p(0.45, 0.2, 0.205) - p(0.55, 0.2, 0.205) against
# data/reference/schafer_turek_3d1z.csv.
# As shipped, 25 spacings across the channel (dx = 0.0164 m, D/dx = 6.1) and
# the outflow face at 152 dx = 2.4928 m, on the lattice. The study's finer
# runs, 33 and 41 across, come from scripts/cylinder_3d.py (docs/cylinder.md).
name: cylinder_3d1z
dimensions: 3
particles:
  spacing: 0.0164            # m, H / 25
domain:
  min: [-0.08, -0.06, -0.06] # m; room for the buffers (4 dx) and 3 wall layers at D/dx >= 6
  max: [2.58, 0.47, 0.47]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [2.4928, 0.41, 0.41]}
  walls:                     # along the buffers too, so that these see the walls
    - {side: below, from: [-0.07, -0.05, 0.0], to: [2.56, 0.46, 0.0], layers: 3}
    - {side: above, from: [-0.07, -0.05, 0.41], to: [2.56, 0.46, 0.41], layers: 3}
    - {side: front, from: [-0.07, 0.0, 0.0], to: [2.56, 0.0, 0.41], layers: 3}
    - {side: back, from: [-0.07, 0.41, 0.0], to: [2.56, 0.41, 0.41], layers: 3}
  obstacles:
    - {name: cylinder, shape: cylinder, centre: [0.5, 0.2, 0.205], diameter: 0.1, axis: z, length: 0.41}
  inflow: {side: left, from: [0.0, 0.0, 0.0], to: [0.0, 0.41, 0.41], profile: duct, speed: 0.45}
  outflow: {side: right, from: [2.4928, 0.0, 0.0], to: [2.4928, 0.41, 0.41], non_reflecting: true}
numerics:
  # The 2D-1 case's scheme (cases/cylinder_re20.yaml): the transport velocity
  # with the wall pressure extrapolated from the fluid.
  wall_pressure: extrapolated
  transport_velocity:
    enabled: true
fluid:
  density: 1.0               # kg/m^3
  viscosity: 1.0e-3          # Pa s (nu = 1e-3 m^2/s)
  reference_speed: 0.6       # m/s, above the fastest flow beside the cylinder
  sound_speed_factor: 10     # c = 6 m/s
time:
  end: 6.0                   # s; c_D and dp as means over 3-6 s (scripts/cylinder.py --since 3)
output:
  every: 0.25                # s
  forces_every: 0.01         # s
