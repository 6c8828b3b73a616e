# The Poiseuille flow of cases/poiseuille.yaml turned a quarter: plates at
# x = 0 and x = 1 mm, flow along y, periodic in y. y is the axis a
# decomposed run cuts into slabs (docs/parallel.md), so its ranks' halos
# hold periodic images (tests/integration/mpi_ranks.sh).
name: poiseuille_across_y
particles:
  spacing: 5.0e-5          # m, L / 20
  smoothing_ratio: 1.3
domain:
  min: [-0.0005, 0.0]
  max: [0.0015, 0.001]
  periodic: [false, true]
geometry:
  fluid:
    - {min: [0.0, 0.0], max: [0.001, 0.001]}
  walls:
    - {side: left, from: [0.0, 0.0], to: [0.0, 0.001], layers: 3}
    - {side: right, from: [0.001, 0.0], to: [0.001, 0.001], layers: 3, velocity: [0.0, 1.0e-5]}
fluid:
  density: 1000.0
  viscosity: 1.0e-3
  body_force: [0.0, 1.0e-4]
  reference_speed: 2.5e-5
  sound_speed: 2.5e-3
time:
  end: 0.1
output:
  every: 0.05
