# Poiseuille flow between two stationary plates, the paper's Table 1 (after
# Morris et al. 1997). Plates 1 mm apart, periodic in x, three layers of
# dynamic boundary particles on each plate. The plates' faces lie at y = 0 and
# y = 1 mm, half a spacing beyond the first and last fluid layers.
# Resolution: 20 particles across (dx = L/N, Eq. 14). For 50 across:
#   coralsph cases/poiseuille.yaml --set particles.spacing=2e-5
name: poiseuille
particles:
  spacing: 5.0e-5          # m, L / 20
  smoothing_ratio: 1.3     # h = 1.3 dx
domain:
  min: [0.0, -0.0005]      # m; room for the wall layers at any resolution
  max: [0.001, 0.0015]
  periodic: [true, false]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [0.001, 0.001]}
  walls:
    - {side: below, from: [0.0, 0.0], to: [0.001, 0.0], layers: 3}
    - {side: above, from: [0.0, 0.001], to: [0.001, 0.001], layers: 3}
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 1.0e-3        # Pa s
  body_force: [1.0e-4, 0.0]  # m/s^2, the pressure-gradient acceleration F
  reference_speed: 1.25e-5 # m/s, F L^2 / (8 nu), the steady centreline speed
  sound_speed: 1.25e-3     # m/s, 100 x the maximum speed (Table 1)
time:
  end: 1.0                 # s; the flow is steady after about 0.5 s (L^2/nu = 1 s)
output:
  every: 0.0225            # s; Morris's comparison times are multiples of 0.0225 s
