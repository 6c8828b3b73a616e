# Schaefer & Turek (1996), benchmark 2D-1: steady flow past a cylinder in a
# channel at Re = U_mean D / nu = 20 (docs/cylinder.md). Channel
# 2.2 m x 0.41 m with no-slip walls, cylinder D = 0.1 m centred at (0.2, 0.2)
# (slightly off the centreline, so that it has a lift), rho = 1, nu = 1e-3,
# parabolic inflow with U_max = 0.3 m/s (U_mean = 0.2 m/s) and an outflow of
# zero-gradient velocity at p = 0 (do-nothing), both faces non-reflecting.
# The fluid's force on the cylinder goes to forces.csv with c_D and c_L
# (U = U_mean, L = D); scripts/cylinder.py gives c_D, c_L, the pressure
# difference and the recirculation length against
# data/reference/schafer_turek_2d1.csv, over 4-8 s (--since 4).
# As shipped, D/dx = 20 with h = 2 dx, minutes on two cores. The study's finer runs:
#   coralsph cases/cylinder_re20.yaml --set particles.spacing=0.0025   # D/dx = 40
# Measured results: docs/cylinder.md.
name: cylinder_re20
particles:
  spacing: 0.005             # m, D / 20
  # h = 2 dx: at the paper's 1.3 dx c_D is 3.4 % high at every D/dx from 10
  # to 60 (the kernel's lattice sums, not the spacing, set the error) and
  # L_a 8-14 % short; at 2 dx both converge (docs/cylinder.md).
  smoothing_ratio: 2.0
domain:
  min: [-0.03, -0.03]        # m; room for the buffers (4 dx) and 4 wall layers
  max: [2.23, 0.44]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [2.2, 0.41]}
  walls:                     # along the buffers too, so that these see the walls
    - {side: below, from: [-0.02, 0.0], to: [2.22, 0.0], layers: 4}     # 4 dx: the support 2h
    - {side: above, from: [-0.02, 0.41], to: [2.22, 0.41], layers: 4}
  obstacles:
    - {name: cylinder, shape: circle, centre: [0.2, 0.2], diameter: 0.1}
  # non_reflecting: a plane sound wave leaves upstream as well; its mean
  # pressure settles over 2 relaxation_time, within the 4-s start-up (at 1 s
  # the inflow still carries 1 % too much water over 4-8 s).
  inflow: {side: left, from: [0.0, 0.0], to: [0.0, 0.41], profile: parabolic, speed: 0.3,
           non_reflecting: true, relaxation_time: 0.5}
  # non_reflecting: the start-up sound wave leaves through the outlet instead
  # of standing between it and the inlet (it swung c_D by +-25 %).
  outflow: {side: right, from: [2.2, 0.0], to: [2.2, 0.41], non_reflecting: true}
numerics:
  # The transport velocity (Adami et al. 2013, as SPHinXsys runs this
  # benchmark) with the wall pressure extrapolated from the fluid: with the
  # paper's scheme a void opens in the wake at start-up, where the pressure
  # falls below the outflow's, and c_D comes out 9 % high (docs/open_boundaries.md §4).
  wall_pressure: extrapolated
  # The ghost velocity extrapolated along each wall particle's normal, the
  # cylinder's rings too: Dp within 1 % at D/dx = 20 and 40, L_a within 1.2 %
  # at every D/dx (the mirror: Dp 2 % off, L_a 6 % short at D/dx = 10).
  wall_velocity: linear
  transport_velocity:
    enabled: true
  # The bulk viscosity damps the channel's long sound waves, delta-SPH the
  # short ones: the standard deviation of c_D is 0.66 % of its mean at
  # D/dx = 20 (0.98 % with delta = 0.1 alone, 1.8 % with neither, 1.4 % with
  # delta = 0.1 and the inflow's profile imposed, which reflects the
  # channel's plane waves); delta = 0.05 keeps dp and L_a closer than 0.1.
  bulk_viscosity:
    coefficient: 1.0         # nu_b = h c = 0.045 m^2/s
  density_diffusion:
    coefficient: 0.05
fluid:
  density: 1.0               # kg/m^3
  viscosity: 1.0e-3          # Pa s (nu = 1e-3 m^2/s)
  reference_speed: 0.45      # m/s: the fastest flow beside the cylinder (0.41 m/s steady, 0.44 at start-up)
  sound_speed_factor: 10     # c = 4.5 m/s, Mach 0.1: density varies by about 1 %
time:
  end: 8.0                   # s; c_D, dp and L_a as means over 4-8 s (scripts/cylinder.py --window 4)
output:
  every: 0.25                # s: 16 snapshots for the means of dp and L_a over 4-8 s
  forces_every: 0.01         # s
  force_reference_speed: 0.2 # m/s, U_mean
  force_reference_length: 0.1  # m, D
