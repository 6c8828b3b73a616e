#!/usr/bin/env python3
"""Checks a growth run's snapshots against the growth rules, from the
snapshots alone (Algorithm 1 lines 7-23 as configured in the run's case).

For every growth step n, the last snapshot of step n-1 (kinds and reserves do
not change during a flow phase) is compared with the snapshot written right
after step n:

  - new coral comes only from fluid whose window-averaged speed (mean_speed,
    kept by the new coral) lies in the band, within the growth cut-off of a
    particle that was live coral before the step;
  - every reserve change is +theta or -1, +theta exactly when the particle's
    local_speed lies in the band (NaN: buried, sub-optimal);
  - a particle dies exactly when its reserves reach the death test;
  - nothing else changes kind (dead stays dead, walls stay walls);
  - with growth.driving_factors, the moving walls of the flow phase after
    step n move at driving_factors[n mod length] times a velocity of the
    case's walls (in the snapshot written right after step n).

With open boundaries the particle set changes between snapshots: the
particles are compared by id; water that entered since the earlier snapshot
counts as the inflow's (it may have grown into coral), and no coral may be
among those that left.

Snapshots of a gravity break-down (phase 'collapse') are skipped: coral moves.

--dead-front also counts, for every growth step, the dead-only front: fluid
that stays fluid although its window-averaged speed lies in the band,
because the only coral within the growth cut-off is dead (before the step).
Those are the growth events the death rule removed; a run with ER0 = inf
would have grown them, so a run whose count stays 0 grows A's colony.

Usage:
    $PYTHON scripts/check_growth_rules.py RUN_DIR [--quiet] [--dead-front]

Exit status 0 when every step passes, 1 with the first violations listed,
2 for bad arguments. Needs numpy, h5py and yaml (Debian: python3-numpy,
python3-h5py, python3-yaml).
"""
from __future__ import annotations

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import requirements  # noqa: E402  (one line and exit 2 when a package is missing)
requirements.require("numpy", "h5py", "yaml")
import coralsph_io as cio  # noqa: E402  (the one snapshot reader)

FLUID, WALL, MOVING_WALL, LIVE, DEAD = cio.FLUID, cio.WALL, cio.MOVING_WALL, cio.LIVE_CORAL, cio.DEAD_CORAL
INFLOW, OUTFLOW = cio.INFLOW_BUFFER, cio.OUTFLOW_BUFFER
DATASETS = ("position", "velocity", "kind", "id", "energetic_reserves", "mean_speed", "local_speed")
# Reserves within this of zero are zero (kReserveRoundOff in include/coralsph/coral/growth.hpp).
RESERVE_ROUND_OFF = 1e-9


def read(path: str) -> dict:
    snap = cio.read_snapshot(path, datasets=DATASETS,
                             required_attributes=("growth_step", "spacing", "case_yaml"))
    for a in ("growth_step", "spacing", "phase", "case_yaml"):
        snap[a] = snap["attrs"][a]
    return snap


def rules_of(case_yaml: str) -> dict:
    import yaml

    case = yaml.safe_load(case_yaml)
    g = case.get("growth", {}) or {}
    d = case.get("domain", {}) or {}
    band = g.get("optimal_speed_band", [0.02, 0.06])
    dims = int(case.get("dimensions", 2))  # 3: positions of three columns, periodic on three axes
    return {
        "theta": float(g.get("theta", 0.5)),
        "band": (float(band[0]), float(band[1])),
        "growth_ratio": float(g.get("neighbour_radius_ratio", 1.5)),
        "death": g.get("death", "below_zero"),  # the schema default (src/config/case_config.cpp)
        "reserve_update": g.get("reserve_update", "start_of_step"),
        "reserve_speed": g.get("reserve_speed", "window_fluid"),
        "conversions": g.get("conversions_per_coral", "unlimited"),
        "speed_window": g.get("speed_window", "steady"),
        "local_speed": (g.get("local_speed", "mean"), g.get("local_speed_solids", "exclude")),
        "reserve_ratio": g.get("reserve_radius_ratio"),
        "smoothing_ratio": float((case.get("particles", {}) or {}).get("smoothing_ratio", 1.3)),
        "driving_factors": [float(f) for f in g.get("driving_factors", [1.0])],
        "wall_velocities": [[float(v) for v in w["velocity"]] for w in ((case.get("geometry", {}) or {}).get("walls")
                                                                       or []) if "velocity" in w],
        # One length an axis (2 or 3: the case's dimensions), 0 where not periodic.
        "period": [float(d["max"][k]) - float(d["min"][k]) if (d.get("periodic") or [False] * dims)[k] else 0.0
                   for k in range(dims)],
    }


def growth_pairs(run_dir: str) -> list[tuple[dict, dict]]:
    """(last snapshot of step n-1, first snapshot of step n) for every n."""
    files = cio.list_snapshots(run_dir)
    if not files:
        raise SystemExit(f"check_growth_rules: no snapshots in {run_dir}/snapshots")
    # The pairs are chosen from the attributes; only their snapshots are read whole.
    last_of, first_of = {}, {}
    for f in files:
        step = int(cio.read_snapshot_attributes(f, required=("growth_step",))["growth_step"])
        last_of[step] = f
        first_of.setdefault(step, f)
    return [(read(last_of[n - 1]), read(first_of[n])) for n in sorted(first_of) if n - 1 in last_of]


def in_band(speed, band):
    import numpy as np

    with np.errstate(invalid="ignore"):
        return (speed >= band[0]) & (speed <= band[1])


def near_live(position, live_before, candidates, radius, period):
    """For each candidate index: is a particle live before the step within radius?"""
    import numpy as np

    live = position[live_before]
    ok = np.zeros(len(candidates), dtype=bool)
    for k, i in enumerate(candidates):
        d = live - position[i]
        for axis in range(len(period)):
            if period[axis] > 0:
                d[:, axis] -= period[axis] * np.round(d[:, axis] / period[axis])
        ok[k] = bool(np.any((d * d).sum(axis=1) < radius * radius))
    return ok


def offsets(position, i, others, period):
    """Squared distances from particle i to the particles others (periodic axes wrapped)."""
    import numpy as np

    d = position[others] - position[i]
    for axis in range(len(period)):
        if period[axis] > 0:
            d[:, axis] -= period[axis] * np.round(d[:, axis] / period[axis])
    return (d * d).sum(axis=1)


def check_one_per_coral(before: dict, after: dict, rules: dict, grown) -> list[str]:
    """growth.conversions_per_coral: one: every live coral particle converts the
    in-band fluid neighbour closest to the band's centre (ties by the smaller
    id), and nothing else converts."""
    import numpy as np

    kb, pos, speed = before["kind"], after["position"], after["mean_speed"]
    band, radius = rules["band"], rules["growth_ratio"] * after["spacing"]
    centre = 0.5 * (band[0] + band[1])
    fluid = np.flatnonzero(np.isin(kb, (FLUID, INFLOW)) & in_band(speed, band))
    picked = set()
    for a in np.flatnonzero(kb == LIVE):
        near = fluid[offsets(pos, a, fluid, rules["period"]) < radius * radius]
        if len(near):
            picked.add(int(min(near, key=lambda b: (abs(speed[b] - centre), int(after["id"][b])))))
    problems = []
    for i in sorted(picked.symmetric_difference(int(g) for g in grown))[:5]:
        problems.append(f"step {after['growth_step']}: particle {after['id'][i]} "
                        f"{'did not convert although' if i in picked else 'converted but is not'} the pick of a "
                        "live coral particle (conversions_per_coral: one)")
    return problems


def check_local_speed(before: dict, after: dict, rules: dict, idx, grown) -> list[str]:
    """The local speed of each reserve update (local_speed: mean over fluid
    only), recomputed from the fluid it reads: under reserve_speed settled or
    reserve_update after_growth the water this step converted is left out."""
    import numpy as np

    if rules["local_speed"] != ("mean", "exclude"):
        return []
    ratio = rules["reserve_ratio"]
    ratio = 2.0 * rules["smoothing_ratio"] if ratio in (None, "") else float(ratio)
    radius = ratio * after["spacing"]
    fluid_mask = np.isin(before["kind"], (FLUID, INFLOW))
    if rules["reserve_speed"] == "settled" or rules["reserve_update"] == "after_growth":
        fluid_mask[grown] = False
    fluid = np.flatnonzero(fluid_mask)
    problems = []
    for i in idx:
        near = fluid[offsets(after["position"], i, fluid, rules["period"]) < radius * radius]
        expected = float(np.mean(after["mean_speed"][near])) if len(near) else float("nan")
        got = after["local_speed"][i]
        if not (np.isnan(expected) and np.isnan(got)) and not np.isclose(got, expected, rtol=1e-9, atol=1e-12):
            problems.append(f"step {after['growth_step']}: particle {after['id'][i]}: local_speed {got:.6g} m/s, "
                            f"expected {expected:.6g} (reserve_speed {rules['reserve_speed']})")
            if len(problems) >= 5:
                break
    return problems


def check_window(snap: dict, rules: dict) -> list[str]:
    """growth.speed_window: a snapshot within a flow phase holds a running
    window (window_duration > 0) under whole_interval from the phase's first
    step, under steady only while averaging."""
    attrs = snap["attrs"]
    if snap["phase"] == "collapse" or "window_duration" not in attrs or int(attrs.get("growth_phase_steps", 0)) == 0:
        return []
    running = float(attrs["window_duration"]) > 0
    expected = rules["speed_window"] == "whole_interval" or bool(attrs.get("growth_averaging", 0))
    if running == expected:
        return []
    return [f"step {snap['growth_step']}: window_duration {float(attrs['window_duration']):.6g} s after "
            f"{int(attrs['growth_phase_steps'])} phase steps (speed_window {rules['speed_window']})"]


def check_current(snap: dict, rules: dict) -> list[str]:
    """growth.driving_factors: the moving walls of the flow phase after growth
    step n at driving_factors[n mod length] times one of the case's wall
    velocities (none to check in a break-down: the walls stand still)."""
    import numpy as np

    factors = rules["driving_factors"]
    walls = snap["kind"] == MOVING_WALL
    if snap["phase"] == "collapse" or factors == [1.0] or not walls.any():
        return []
    n = int(snap["growth_step"])
    factor = factors[n % len(factors)]
    velocity = snap["velocity"][walls]
    ok = np.zeros(len(velocity), dtype=bool)
    for v in rules["wall_velocities"]:
        ok |= np.all(np.isclose(velocity, factor * np.asarray(v), rtol=1e-12, atol=0), axis=1)
    if ok.all():
        return []
    return [f"step {n}: {int(np.sum(~ok))} moving wall particles not at {factor:g} x the case's wall velocity "
            f"(driving_factors {factors}), e.g. {velocity[~ok][0].tolist()} m/s"]


def common_particles(before: dict, after: dict) -> tuple[dict, dict, list[str]]:
    """The two snapshots on after's particles, in its order: those that left
    are dropped (a problem for each coral particle among them: coral never
    leaves through an open face), and those that entered since `before` (new
    ids of the inflow's conveyor) join `before` as inflow buffer particles
    without reserves: the water they were, which may have grown into coral."""
    import numpy as np

    if np.array_equal(before["id"], after["id"]):
        return before, after, []
    _, ib, ia = np.intersect1d(before["id"], after["id"], assume_unique=True, return_indices=True)
    problems = []
    left = np.setdiff1d(np.arange(len(before["id"])), ib)
    for i in left[np.isin(before["kind"][left], (LIVE, DEAD))][:5]:
        problems.append(f"step {after['growth_step']}: coral particle {before['id'][i]} left the domain")
    joined = {**before}
    for d in DATASETS:
        values = np.array(after[d], copy=True)
        values[ia] = before[d][ib]
        joined[d] = values
    entered = np.setdiff1d(np.arange(len(after["id"])), ia)
    joined["kind"][entered] = INFLOW
    joined["energetic_reserves"][entered] = np.nan
    return joined, after, problems


def check_step(before: dict, after: dict, rules: dict) -> list[str]:
    import numpy as np

    before, after, problems = common_particles(before, after)
    n = after["growth_step"]
    kb, ka = before["kind"], after["kind"]
    band = rules["band"]
    local = after["local_speed"]
    grown = np.flatnonzero(np.isin(kb, (FLUID, INFLOW)) & (ka == LIVE))
    if len(grown):
        speeds_ok = in_band(after["mean_speed"][grown], band)
        near_ok = near_live(after["position"], kb == LIVE, grown, rules["growth_ratio"] * after["spacing"],
                            rules["period"])
        for i in grown[~(speeds_ok & near_ok)][:5]:
            problems.append(f"step {n}: particle {after['id'][i]} became coral with mean_speed "
                            f"{after['mean_speed'][i]:.5g} m/s (band {band}) or away from live coral")
    if rules["conversions"] == "one":
        problems += check_one_per_coral(before, after, rules, grown)
    allowed = {(FLUID, FLUID), (FLUID, LIVE), (LIVE, LIVE), (LIVE, DEAD), (DEAD, DEAD), (WALL, WALL),
               (MOVING_WALL, MOVING_WALL),
               # open faces: water enters, crosses the domain (within a long
               # flow phase), leaves and comes back; it may grow into coral
               (INFLOW, INFLOW), (INFLOW, FLUID), (INFLOW, OUTFLOW), (INFLOW, LIVE), (FLUID, OUTFLOW),
               (OUTFLOW, OUTFLOW), (OUTFLOW, FLUID)}
    if rules["reserve_update"] == "after_growth":
        allowed.add((FLUID, DEAD))
    for a, b in {(int(x), int(y)) for x, y in zip(kb, ka)} - allowed:
        problems.append(f"step {n}: a particle changed kind {a} -> {b}")
    updated = kb == LIVE
    if rules["reserve_update"] == "after_growth":
        updated = updated | ((kb == FLUID) & (ka != FLUID))
    stray = np.flatnonzero(~updated & np.isfinite(local))
    for i in stray[:5]:
        problems.append(f"step {n}: particle {after['id'][i]} has a local_speed but no reserve update")
    idx = np.flatnonzero(updated)
    problems += check_local_speed(before, after, rules, idx, grown)
    # New coral (after_growth) starts at ER0, which no earlier snapshot holds:
    # only its death test is checked below.
    old = idx[kb[idx] == LIVE]
    er_before, er_after = before["energetic_reserves"][old], after["energetic_reserves"][old]
    expected = np.where(in_band(local[old], band), er_before + rules["theta"], er_before - 1.0)
    wrong = np.isfinite(er_before) & ~np.isclose(er_after, expected, rtol=0, atol=1e-9)
    for i in old[wrong][:5]:
        problems.append(f"step {n}: particle {after['id'][i]}: reserves {before['energetic_reserves'][i]:.6g} -> "
                        f"{after['energetic_reserves'][i]:.6g} with local_speed {local[i]:.5g} m/s "
                        f"(expected +{rules['theta']:g} in the band {band}, -1 outside)")
    er_after = after["energetic_reserves"][idx]
    # Zero within the solver's kReserveRoundOff (include/coralsph/coral/growth.hpp): the
    # reserves are sums of theta and unit losses, zero in exact arithmetic.
    dead_test = er_after <= RESERVE_ROUND_OFF if rules["death"] == "at_zero" else er_after < -RESERVE_ROUND_OFF
    wrong_death = (ka[idx] == DEAD) != dead_test
    for i in idx[wrong_death][:5]:
        problems.append(f"step {n}: particle {after['id'][i]} with reserves {after['energetic_reserves'][i]:.6g} "
                        f"is {'dead' if ka[i] == DEAD else 'live'} (death: {rules['death']})")
    return problems


def dead_front(before: dict, after: dict, rules: dict) -> int:
    """In-band fluid after the step within the growth cut-off of coral dead
    before it and of no coral live before it."""
    import numpy as np

    before, after, _ = common_particles(before, after)
    still = np.flatnonzero((before["kind"] == FLUID) & (after["kind"] == FLUID))
    band = still[in_band(after["mean_speed"][still], rules["band"])]
    if len(band) == 0 or not np.any(before["kind"] == DEAD):
        return 0
    radius = rules["growth_ratio"] * after["spacing"]
    near_dead = near_live(after["position"], before["kind"] == DEAD, band, radius, rules["period"])
    near_alive = near_live(after["position"], before["kind"] == LIVE, band, radius, rules["period"])
    return int(np.sum(near_dead & ~near_alive))


def dead_front_run(run_dir: str) -> list[tuple[int, int]]:
    """(growth step, dead-only front) for every growth step outside a break-down."""
    return [(int(a["growth_step"]), dead_front(b, a, rules_of(a["case_yaml"])))
            for b, a in growth_pairs(run_dir) if "collapse" not in (b["phase"], a["phase"])]


def check_run(run_dir: str) -> tuple[int, int, list[str]]:
    """(growth steps checked, reserve updates checked, problems)."""
    import numpy as np

    steps = updates = 0
    problems: list[str] = []
    for before, after in growth_pairs(run_dir):
        if "collapse" in (before["phase"], after["phase"]):
            continue
        rules = rules_of(after["case_yaml"])
        problems += check_window(before, rules)
        problems += check_current(after, rules)
        problems += check_step(before, after, rules)
        steps += 1
        updates += int(np.sum(before["kind"] == LIVE))
    return steps, updates, problems


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--dead-front", action="store_true",
                   help="also print each growth step's in-band fluid next to dead coral only")
    a = p.parse_args(argv)
    if not os.path.isdir(a.run_dir):
        print(f"check_growth_rules: {a.run_dir}: not a directory", file=sys.stderr)
        return 2
    steps, updates, problems = check_run(a.run_dir)
    if steps == 0:
        print(f"check_growth_rules: {a.run_dir}: no growth step to check", file=sys.stderr)
        return 1
    for line in problems[:20]:
        print(line)
    if a.dead_front:
        counts = dead_front_run(a.run_dir)
        print("dead-only front (growth step: in-band fluid particles): " +
              ", ".join(f"{n}: {c}" for n, c in counts if c) + f"; total {sum(c for _, c in counts)}")
    if not a.quiet or problems:
        print(f"check_growth_rules: {steps} growth steps, {updates} reserve updates checked, "
              f"{len(problems)} violations")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
