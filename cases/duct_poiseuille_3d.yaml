# Poiseuille flow in a square duct (3D): the 2D case's channel (cases/
# poiseuille.yaml, after Morris et al. 1997) closed by walls on all four
# sides. Duct 1 mm x 1 mm, periodic along x over 8 spacings (the 6h a
# periodic axis needs), three layers of dynamic boundary particles on each
# wall, driven by the body force F; the steady profile is the series
# solution of the duct (scripts/duct_poiseuille.py), its centreline speed
# 0.0737 F L^2 / nu = 7.37e-6 m/s. The walls' faces lie at y, z = 0 and 1 mm.
# Resolution: 10 particles across (dx = L/N). For 20 across:
#   coralsph cases/duct_poiseuille_3d.yaml --set particles.spacing=5e-5 \
#     --set domain.max=[0.0004,0.0013,0.0013] --set geometry.fluid.0.max=[0.0004,0.001,0.001] ...
# (scripts/duct_poiseuille.py builds each resolution's case).
name: duct_poiseuille_3d
dimensions: 3
particles:
  spacing: 1.0e-4          # m, L / 10
  smoothing_ratio: 1.3
domain:
  min: [0.0, -0.0003, -0.0003]   # m; room for 3 wall layers
  max: [0.0008, 0.0013, 0.0013]
  periodic: [true, false, false]
geometry:
  fluid:
    - {min: [0.0, 0.0, 0.0], max: [0.0008, 0.001, 0.001]}
  walls:
    - {side: below, from: [0.0, -0.0003, 0.0], to: [0.0008, 0.0013, 0.0], layers: 3}
    - {side: above, from: [0.0, -0.0003, 0.001], to: [0.0008, 0.0013, 0.001], layers: 3}
    - {side: front, from: [0.0, 0.0, 0.0], to: [0.0008, 0.0, 0.001], layers: 3}
    - {side: back, from: [0.0, 0.001, 0.0], to: [0.0008, 0.001, 0.001], layers: 3}
fluid:
  density: 1000.0          # kg/m^3
  viscosity: 1.0e-3        # Pa s
  body_force: [1.0e-4, 0.0, 0.0]  # m/s^2, the pressure-gradient acceleration F
  reference_speed: 7.4e-6  # m/s, the steady centreline speed
  sound_speed: 7.4e-4      # m/s, 100 x the maximum speed (as Table 1)
time:
  end: 1.0                 # s; L^2/nu = 1 s, the slowest mode e^(-2 pi^2 t) is gone
output:
  every: 0.25              # s
