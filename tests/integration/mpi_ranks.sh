#!/usr/bin/env bash
# One run over several processes (docs/parallel.md): every snapshot of a run
# on 1, 2, 3 and 4 ranks (mpirun --oversubscribe) is bitwise that of the
# same build without mpirun: Poiseuille, Couette, the cavity at Re 100
# (re-partitioned as its balance moves; with the delta-SPH term) and at
# Re 1000 (transport velocity, extrapolated wall pressure), a channel periodic along the slab axis (its
# halos hold periodic images), the 3D duct, and slabs across x (numerics.slab_axis); with their tables the forces
# on two bodies (forces.csv), the cavity's energy budget (energy.csv), and
# coral_quick and coral_quick_3d over a few growth steps, a break-down and
# a varying current, and with food (growth.csv); open boundaries: a channel,
# the Schafer-Turek cylinder (forces.csv; with a non-reflecting inflow) and coral_current (growth.csv). A
# flow run, a growth run and an open channel on 4 ranks restarted on 2
# continue bitwise. A refusal on the root (geometry, initial flow, restart)
# ends every rank with exit 2.
#   mpi_ranks.sh CORALSPH SOURCE_DIR PYTHON
set -u
bin="$1"; src="$2"; python="$3"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
say_fail() { echo "FAIL: $*"; fail=1; }
# mpirun as root (CI) and in containers: allowed, more ranks than cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
# Waiting ranks yield their core: more ranks than cores, and other tests beside them.
export OMPI_MCA_mpi_yield_when_idle=1
mpi() { local n="$1"; shift; mpirun --oversubscribe -np "$n" "$@"; }
# A machine where mpirun cannot start two processes at all (no shared memory,
# no loopback): skipped (77), with mpirun's own words, not failed.
if ! mpi 2 true >"$tmp/probe.out" 2>&1; then
  echo "SKIP: mpirun cannot start 2 processes on this machine:"; cat "$tmp/probe.out"; exit 77
fi
same() { "$python" "$src/scripts/compare_runs.py" "$1" "$2" >"$tmp/cmp.out" 2>&1 || { say_fail "$3"; cat "$tmp/cmp.out"; }; }

# Runs case ($1, name $2, then --set overrides) without mpirun and on 1-4 ranks.
check_case() {
  local case_file="$1" name="$2"; shift 2
  local common=(--threads 1 --quiet "$@")
  "$bin" "$case_file" --output "$tmp/$name.single" "${common[@]}" || { say_fail "$name: the run failed"; return; }
  for n in 1 2 3 4; do
    if mpi "$n" "$bin" "$case_file" --output "$tmp/$name.$n" "${common[@]}"; then
      same "$tmp/$name.single" "$tmp/$name.$n" "$name on $n ranks differs from one process"
    else
      say_fail "$name on $n ranks failed"
    fi
  done
  echo "$name: 1-4 ranks bitwise as one process"
}

check_case "$src/cases/poiseuille.yaml" poiseuille --set time.end=0.1 --set output.every=0.05
check_case "$src/cases/couette.yaml" couette --set time.end=0.1 --set output.every=0.05
# The cavity re-partitioned at every sort where a better balanced cut exists (numerics.rebalance_above=0): still bitwise.
check_case "$src/cases/cavity_re100.yaml" cavity --set particles.spacing=0.02 --set time.end=1.0 --set output.every=0.25 \
  --set numerics.rebalance_above=0
grep -q "; [1-9][0-9]* repartitions" "$tmp/cavity.4/run.log" ||
  { say_fail "the cavity on 4 ranks never re-partitioned"; tail -n 1 "$tmp/cavity.4/run.log"; }
check_case "$src/cases/cavity_re1000.yaml" cavity_transport --set particles.spacing=0.02 --set time.end=0.3 \
  --set output.every=0.1
check_case "$src/cases/cavity_re100.yaml" delta_sph --set particles.spacing=0.02 --set time.end=0.3 \
  --set output.every=0.1 --set numerics.density_diffusion.coefficient=0.1
# The delta-SPH term in the lanes with the transport velocity's extra row, and in 3D.
check_case "$src/cases/cavity_re1000.yaml" delta_transport --set particles.spacing=0.02 --set time.end=0.2 \
  --set output.every=0.1 --set numerics.density_diffusion.coefficient=0.1
check_case "$src/cases/duct_poiseuille_3d.yaml" duct_delta --set time.end=0.01 --set output.every=0.005 \
  --set numerics.density_diffusion.coefficient=0.1
check_case "$src/tests/data/poiseuille_across_y.yaml" across_y
check_case "$src/cases/duct_poiseuille_3d.yaml" duct --set time.end=0.02 --set output.every=0.01
# Slabs across x (numerics.slab_axis: x, the cells numbered with x outermost):
# periodic along the slab axis, and in 3D the lane tiles across y and z.
check_case "$src/cases/poiseuille.yaml" poiseuille_x --set time.end=0.1 --set output.every=0.05 \
  --set numerics.slab_axis=x
check_case "$src/cases/duct_poiseuille_3d.yaml" duct_x --set time.end=0.02 --set output.every=0.01 \
  --set numerics.slab_axis=x

# Growth, forces and the energy budget: every snapshot and growth.csv,
# forces.csv or energy.csv, on 1-4 ranks, bitwise as one process.
check_tables() {
  local case_file="$1" name="$2"; shift 2
  local common=(--threads 1 --quiet "$@")
  "$bin" "$case_file" --output "$tmp/$name.single" "${common[@]}" || { say_fail "$name: the run failed"; return; }
  for n in 1 2 3 4; do
    mpi "$n" "$bin" "$case_file" --output "$tmp/$name.$n" "${common[@]}" || { say_fail "$name on $n ranks failed"; continue; }
    "$python" "$src/scripts/compare_runs.py" "$tmp/$name.single" "$tmp/$name.$n" --tables >"$tmp/cmp.out" 2>&1 ||
      { say_fail "$name on $n ranks differs from one process"; cat "$tmp/cmp.out"; }
  done
  echo "$name: 1-4 ranks bitwise as one process, its tables too"
}
check_tables "$src/cases/coral_quick.yaml" coral_quick --set growth.steps=4
# A colony on the periodic boundary, slabs across it: the growth step gathers the whole periodic axis.
check_tables "$src/cases/coral_quick.yaml" coral_edge --set growth.steps=3 --set "growth.seed_points=[[0.0, 0.0]]" \
  --set numerics.slab_axis=x
# A growth step gathers the colony and what lies within its reach, not the whole set.
gathered=$(grep -o "gathered [0-9]* of [0-9]*" "$tmp/coral_quick.2/run.log" | tail -1)
read -r _ part _ whole <<<"$gathered"
if [ -n "$gathered" ] && [ $((part * 10)) -lt "$whole" ]; then echo "coral_quick on 2 ranks: the growth step $gathered particles"
else say_fail "coral_quick on 2 ranks: the growth step should gather under a tenth of the set, got '$gathered'"; fi
check_tables "$src/cases/coral_quick_3d.yaml" coral_quick_3d --set growth.steps=1
check_tables "$src/cases/coral_quick_3d.yaml" coral_quick_3d_x --set growth.steps=1 --set numerics.slab_axis=x
# The buoyancy of two bodies in a tank at rest (forces.csv) and the cavity's energy budget (energy.csv).
check_tables "$src/tests/data/buoyancy_tank.yaml" buoyancy --set time.end=0.1 --set output.every=0.05
check_tables "$src/cases/cavity_re1000.yaml" energy --set particles.spacing=0.02 --set time.end=0.3 \
  --set output.every=0.1 --set output.energy_every=0.01
# Food: carried, diffused, relaxed and taken up by the live coral (growth.csv's food columns).
check_tables "$src/cases/coral_food.yaml" food --set growth.steps=3
# A break-down: the framework released, its rubble falling and landing, broken again three times.
check_tables "$src/tests/data/coral_tiny_collapse.yaml" collapse
# A varying current (growth.driving_factors): the moving walls and the flow scaled at each growth step.
check_tables "$src/cases/coral_quick.yaml" driving --set growth.steps=3 --set "growth.driving_factors=[1.0,0.5]"

# A growth run on 4 ranks to growth step 2, restarted on 2 to step 4: bitwise the run to 4 on one process.
mpi 4 "$bin" "$src/cases/coral_quick.yaml" --output "$tmp/grow_legs" --threads 1 --quiet --set growth.steps=2 ||
  say_fail "the growth leg on 4 ranks failed"
mpi 2 "$bin" "$src/cases/coral_quick.yaml" --output "$tmp/grow_legs" --restart latest --threads 1 --quiet \
  --set growth.steps=4 || say_fail "the growth restart on 2 ranks failed"
"$python" "$src/scripts/compare_runs.py" "$tmp/coral_quick.single" "$tmp/grow_legs" --tables >"$tmp/cmp.out" 2>&1 ||
  { say_fail "a growth run on 4 ranks restarted on 2 differs from one process"; cat "$tmp/cmp.out"; }
echo "growth restart: 4 ranks, then 2, bitwise as one process"

# A restart on another rank count: 4 ranks to 0.05 s, 2 ranks on to 0.1 s.
leg=(--threads 1 --quiet --set time.end=0.1 --set output.every=0.025)
"$bin" "$src/cases/couette.yaml" --output "$tmp/whole" "${leg[@]}"
mpi 4 "$bin" "$src/cases/couette.yaml" --output "$tmp/legs" --threads 1 --quiet --set time.end=0.05 \
  --set output.every=0.025 || say_fail "the first leg on 4 ranks failed"
mpi 2 "$bin" "$src/cases/couette.yaml" --output "$tmp/legs" --restart latest "${leg[@]}" ||
  say_fail "the restart on 2 ranks failed"
same "$tmp/whole" "$tmp/legs" "4 ranks restarted on 2 differ from one process"
echo "restart: 4 ranks, then 2, bitwise as one process"

# Open boundaries: particles enter and leave on every rank, the new ones
# numbered and the masses summed as one process does.
check_case "$src/tests/data/open_channel.yaml" open_channel --set time.end=0.4 --set output.every=0.1
check_tables "$src/cases/cylinder_re20.yaml" cylinder --set particles.spacing=0.01 --set "domain.min=[-0.05,-0.05]" \
  --set "domain.max=[2.25,0.46]" --set "geometry.walls.0.from=[-0.04,0.0]" --set "geometry.walls.0.to=[2.24,0.0]" \
  --set "geometry.walls.1.from=[-0.04,0.41]" --set "geometry.walls.1.to=[2.24,0.41]" --set output.every=0.05 \
  --set time.end=0.15
# The case's non-reflecting inflow sums its face's mean pressure over every
# rank's strip; the profile imposed instead, as the other open cases do.
check_tables "$src/cases/cylinder_re20.yaml" cylinder_imposed --set particles.spacing=0.01 --set "domain.min=[-0.05,-0.05]" \
  --set "domain.max=[2.25,0.46]" --set "geometry.walls.0.from=[-0.04,0.0]" --set "geometry.walls.0.to=[2.24,0.0]" \
  --set "geometry.walls.1.from=[-0.04,0.41]" --set "geometry.walls.1.to=[2.24,0.41]" --set output.every=0.05 \
  --set time.end=0.1 --set "geometry.inflow={side: left, from: [0.0, 0.0], to: [0.0, 0.41], profile: parabolic, speed: 0.3}"
# Slabs along the channel: the inflow, the cylinder and the outflow on different ranks.
check_tables "$src/cases/cylinder_re20.yaml" cylinder_x --set particles.spacing=0.01 --set "domain.min=[-0.05,-0.05]" \
  --set "domain.max=[2.25,0.46]" --set "geometry.walls.0.from=[-0.04,0.0]" --set "geometry.walls.0.to=[2.24,0.0]" \
  --set "geometry.walls.1.from=[-0.04,0.41]" --set "geometry.walls.1.to=[2.24,0.41]" --set output.every=0.05 \
  --set time.end=0.15 --set numerics.slab_axis=x
check_tables "$src/cases/coral_current.yaml" coral_current --set growth.steps=1 \
  --set growth.steady_state.spin_up_steps=400
# An open channel on 4 ranks to 0.2 s, restarted on 2 to 0.4 s: bitwise the whole run.
open_leg=(--threads 1 --quiet --set output.every=0.1)
mpi 4 "$bin" "$src/tests/data/open_channel.yaml" --output "$tmp/open_legs" "${open_leg[@]}" --set time.end=0.2 ||
  say_fail "the open channel's leg on 4 ranks failed"
mpi 2 "$bin" "$src/tests/data/open_channel.yaml" --output "$tmp/open_legs" --restart latest "${open_leg[@]}" \
  --set time.end=0.4 || say_fail "the open channel's restart on 2 ranks failed"
same "$tmp/open_channel.single" "$tmp/open_legs" "an open channel on 4 ranks restarted on 2 differs from one process"
echo "open channel restart: 4 ranks, then 2, bitwise as one process"

# The root alone builds the set, maps the initial flow and reads a restart's
# particles: a refusal there ends every rank with exit 2 and its message, no hang.
refused_on_ranks() {
  local name="$1" want="$2"; shift 2
  timeout 120 mpirun --oversubscribe -np 3 "$bin" "$@" --threads 1 --quiet >"$tmp/refused.out" 2>&1; local rc=$?
  if [ "$rc" != 2 ] || ! grep -qF -- "$want" "$tmp/refused.out"; then
    say_fail "$name on 3 ranks: exit $rc (want 2) with '$want'"; cat "$tmp/refused.out"
  else echo "$name on 3 ranks: refused (exit 2)"; fi
}
refused_on_ranks "a geometry refused" "geometry.obstacles.1 (b): overlaps geometry.obstacles.0 (a)" \
  "$src/cases/cylinder_re20.yaml" --output "$tmp/refused_geometry" \
  --set 'geometry.obstacles=[{name: a, shape: circle, centre: [0.2, 0.2], diameter: 0.1}, {name: b, shape: circle, centre: [0.2, 0.2], diameter: 0.1}]'
refused_on_ranks "an initial flow of another geometry" "geometry.initial_flow:" "$src/cases/coral_quick.yaml" \
  --output "$tmp/refused_flow" --set "geometry.initial_flow=$(ls "$tmp"/poiseuille.single/snapshots/snapshot_*.h5 | tail -1)"
refused_on_ranks "a restart of another case" "cannot continue this snapshot" "$src/cases/coral_quick.yaml" \
  --output "$tmp/grow_legs" --restart latest --set growth.steps=4 --set fluid.viscosity=2e-3
# A snapshot whose particles the root cannot read (the other ranks read its state alone).
cp -r "$tmp/grow_legs" "$tmp/broken_legs"
"$python" -c "import h5py, sys; h = h5py.File(sys.argv[1], 'a'); del h['velocity']; h.close()" \
  "$(ls "$tmp"/broken_legs/snapshots/snapshot_*.h5 | tail -1)"
refused_on_ranks "a restart snapshot without velocities" "snapshot has no dataset 'velocity'" \
  "$src/cases/coral_quick.yaml" --output "$tmp/broken_legs" --restart latest --set growth.steps=5

[ "$fail" -eq 0 ] && echo "mpi_ranks: all passed"
exit "$fail"
