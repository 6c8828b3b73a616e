#!/usr/bin/env python3
"""Readers of coralsph's output files (docs/input_output.md), for every script.

    read_snapshot(path)             one snapshot: datasets as numpy arrays,
                                    'attrs' (time, step, growth_step, phase, ...)
                                    and 'path'
    read_snapshot_attributes(path)  its attributes alone (no particle data read)
    list_snapshots(run_dir)         DIR/snapshots/snapshot_*.h5, in order
    case_name(case_yaml)            the case's name from the case_yaml attribute
    read_growth_csv(path)           growth.csv as {column: [float, ...]}
    read_forces_csv(path)           forces.csv as {column: [...]} ('body' as str)
    read_energy_csv(path)           energy.csv as {column: [float, ...]}
    FLUID, WALL, MOVING_WALL, LIVE_CORAL, DEAD_CORAL
                                    the particle kinds (the uint8 dataset 'kind')

Problems (a missing file or directory, a file that is not a snapshot, a
malformed growth.csv) raise OutputError with a one-line message.

The growth.csv reader needs only the standard library (scripts/sweep.py runs
without numpy); numpy and h5py are imported by the snapshot readers.
"""

from __future__ import annotations

import csv
import glob
import math
import os
import re

# The particle kinds, as in the 'kind' dataset (include/coralsph/core/particles.hpp).
FLUID, WALL, MOVING_WALL, LIVE_CORAL, DEAD_CORAL = 0, 1, 2, 3, 4
INFLOW_BUFFER, OUTFLOW_BUFFER = 5, 6   # open boundaries (include/coralsph/fluid/open_boundaries.hpp)
KIND_NAMES = {FLUID: "fluid", WALL: "wall", MOVING_WALL: "moving wall",
              LIVE_CORAL: "live coral", DEAD_CORAL: "dead coral",
              INFLOW_BUFFER: "inflow buffer", OUTFLOW_BUFFER: "outflow buffer"}

DIMENSION = 2     # a 2D run's columns; a 3D run's snapshots (dimensions: 3) hold 3
DIMENSIONS = (2, 3)
# The particle datasets of N x D values (D: the run's dimension, the columns
# of 'position'); the others hold N values,
# except restart_state (the run loop's named numbers). The fields themselves
# are declared in for_each_field (include/coralsph/core/particles.hpp).
VECTOR_DATASETS = ("position", "velocity", "velocity_previous", "background_acceleration", "grid_position",
                   "wall_face")
NON_PARTICLE_DATASETS = ("restart_state",)
# In every snapshot; read_snapshot requires them when it reads all datasets.
REQUIRED_DATASETS = ("position", "velocity", "kind")
# Absent from the snapshots of older versions: NaN, as src/output/snapshots.cpp reads them.
OPTIONAL_DATASETS = ("local_speed",)
# Absent from the snapshots of older versions: these values.
DEFAULT_ATTRIBUTES = {"phase": "flow"}
COLLAPSE_PHASE = "collapse"   # the 'phase' attribute during a gravity break-down

SNAPSHOT_GLOB = "snapshot_*.h5"

# growth.csv's header, as src/output/growth_table.cpp writes it (kGrowthColumns).
GROWTH_COLUMNS = ("growth_step", "time", "years", "coral", "live", "dead", "live_ratio",
                  "mean_reserves_live", "relative_reserves", "colony_height", "colony_width",
                  "flow_steps", "forced", "food_captured", "fed")


class OutputError(Exception):
    """A missing or unreadable coralsph output file or directory; the message is one line."""


# ------------------------------------------------------------------ snapshots

def attribute_value(value):
    """An HDF5 attribute as a Python value: bytes decoded, numpy scalars unwrapped."""
    import numpy as np

    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return attribute_value(value.item())
    if isinstance(value, np.generic):
        return value.item()
    return value


def _attributes(f, path: str, required) -> dict:
    attrs = dict(DEFAULT_ATTRIBUTES)
    attrs.update({k: attribute_value(v) for k, v in f.attrs.items()})
    for name in required:
        if name not in attrs:
            raise OutputError(f"snapshot {path} has no attribute '{name}'")
    return attrs


def read_snapshot_attributes(path: str, required=()) -> dict:
    """The snapshot's attributes (time, step, growth_step, phase, spacing,
    smoothing_length, last_dt, case_yaml, version, ...); phase is 'flow' for
    snapshots written before it existed. OutputError when the file cannot be
    read or lacks one of the required attributes."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            return _attributes(f, path, required)
    except OSError as exc:
        raise OutputError(f"cannot read snapshot {path}: {exc}") from exc


def read_snapshot(path: str, datasets=None, required_attributes=()) -> dict:
    """One snapshot: {dataset name: numpy array, 'attrs': dict, 'path': path}.

    datasets: the names to read, each required (default: all, of which
    REQUIRED_DATASETS are required). Particles are in id order, as
    written; 'kind' is uint8; a missing local_speed (older snapshots) is NaN.
    Each particle dataset must have the rows of the others, and position,
    velocity and velocity_previous D columns, D = 2 or 3 (the run's dimension,
    dimensions(snap)). OutputError when the file
    cannot be read, lacks a dataset or a required attribute, or has a dataset
    of the wrong shape.
    """
    import h5py
    import numpy as np

    try:
        with h5py.File(path, "r") as f:
            names = (list(datasets) if datasets is not None else
                     list(REQUIRED_DATASETS) + [n for n in f.keys()
                                                if isinstance(f[n], h5py.Dataset) and n not in REQUIRED_DATASETS])
            snap = {}
            for name in names:
                if name in f:
                    snap[name] = f[name][()]
                elif name not in OPTIONAL_DATASETS:
                    raise OutputError(f"snapshot {path} has no '{name}' dataset")
            attrs = _attributes(f, path, required_attributes)
    except OSError as exc:
        raise OutputError(f"cannot read snapshot {path}: {exc}") from exc
    particle = [n for n in snap if n not in NON_PARTICLE_DATASETS]
    rows = len(snap["position"]) if "position" in snap else (len(snap[particle[0]]) if particle else 0)
    vectors = [snap[n] for n in particle if n in VECTOR_DATASETS and snap[n].ndim == 2]
    columns = snap["position"].shape[-1] if "position" in snap and snap["position"].ndim == 2 else (
        vectors[0].shape[1] if vectors else DIMENSION)
    if columns not in DIMENSIONS:
        raise OutputError(f"snapshot {path}: {columns} columns of vectors, not 2 or 3")
    for name in particle:
        want = (rows, columns) if name in VECTOR_DATASETS else (rows,)
        if snap[name].shape != want:
            raise OutputError(f"snapshot {path}: dataset '{name}' has shape {snap[name].shape}, not {want}")
    for name in OPTIONAL_DATASETS:
        if name not in snap and (datasets is None or name in datasets):
            snap[name] = np.full(rows, np.nan)
    if "kind" in snap:
        snap["kind"] = snap["kind"].astype(np.uint8)
    snap["attrs"] = attrs
    snap["path"] = path
    return snap


def dimensions(snap: dict) -> int:
    """The run's dimension, 2 or 3: the columns of a snapshot's position."""
    return int(snap["position"].shape[1]) if "position" in snap else DIMENSION


def restart_values(snap: dict) -> dict[str, float]:
    """The run loop's named numbers of a snapshot read with 'restart_state'
    (src/setup/restart.cpp: open_mass_in, growth_phase_steps, ...): {name: value}."""
    names = snap["attrs"].get("restart_state_names", "")
    if isinstance(names, bytes):
        names = names.decode()
    names = names.split(",") if isinstance(names, str) else list(names)
    return dict(zip(names, snap["restart_state"].tolist()))


def case_name(case_yaml: str) -> str | None:
    """The case's name from a case_yaml attribute (or a case file's text); None when it has none."""
    m = re.search(r"^name\s*:\s*(\S+)", str(case_yaml), re.M)
    return m.group(1) if m else None


def list_snapshots(run_dir: str, required: bool = False) -> list[str]:
    """The snapshot files of a run, in order: RUN_DIR/snapshots/snapshot_*.h5,
    or RUN_DIR/snapshot_*.h5 when RUN_DIR is the snapshots folder itself (the
    diagnostic snapshot of a failed run is not one). Empty when there are none,
    unless required. OutputError when run_dir does not exist."""
    if not os.path.isdir(run_dir):
        raise OutputError(f"run directory {run_dir} does not exist")
    for d in (os.path.join(run_dir, "snapshots"), run_dir):
        paths = sorted(glob.glob(os.path.join(d, SNAPSHOT_GLOB)))
        if paths:
            return paths
    if required:
        raise OutputError(f"no snapshots in {run_dir} (looked for snapshots/{SNAPSHOT_GLOB})")
    return []


# ----------------------------------------------------------------- growth.csv

def _number(text: str) -> float:
    text = text.strip()
    return math.nan if text == "" else float(text)   # also nan, -nan, inf (infinite reserves)


def _csv_table(path: str, required) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """A CSV table's header and its non-empty rows with their line numbers.
    OutputError when it is empty, lacks a column of `required` or has a row
    that is not as long as the header."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise OutputError(f"{path} is empty") from None
        missing = [c for c in required if c not in header]
        if missing:
            raise OutputError(f"{path} lacks column(s) {', '.join(missing)}")
        rows = []
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != len(header):
                raise OutputError(f"{path}:{lineno}: {len(row)} fields, the header has {len(header)}")
            rows.append((lineno, row))
    return header, rows


def growth_csv_path(path: str) -> str:
    """RUN_DIR/growth.csv for a run directory, else path itself."""
    return os.path.join(path, "growth.csv") if os.path.isdir(path) else path


def read_growth_csv(path: str, required=("growth_step",)) -> dict[str, list[float]]:
    """growth.csv (the file, or the run directory that holds it) as
    {column: list of float}, the columns of its header (GROWTH_COLUMNS for
    this version), the rows sorted by growth_step (stably).

    Empty fields and 'nan' are NaN; integer columns are floats too. An empty
    table (a header only) gives empty lists. OutputError when the file is
    missing or empty, lacks a column of `required`, or has a row that is not
    as long as the header or holds something other than a number.
    """
    path = growth_csv_path(path)
    if not os.path.isfile(path):
        parent = os.path.dirname(path) or "."
        if not os.path.isdir(parent):
            raise OutputError(f"run directory {parent} does not exist")
        raise OutputError(f"no growth.csv in {parent}")
    header, lines = _csv_table(path, required)
    rows = []
    for lineno, row in lines:
        try:
            rows.append([_number(c) for c in row])
        except ValueError:
            raise OutputError(f"{path}:{lineno}: a field is not a number") from None
    if "growth_step" in header:
        k = header.index("growth_step")
        rows.sort(key=lambda r: (math.isnan(r[k]), r[k]))
    return {name: [r[i] for r in rows] for i, name in enumerate(header)}


# ----------------------------------------------------------------- forces.csv

# forces.csv's first columns, as src/output/force_table.cpp writes them (c_D, c_L
# follow when the case gives a reference speed and length).
FORCE_COLUMNS = ("time", "body", "Fx", "Fy", "Fx_pressure", "Fy_pressure", "Fx_viscous", "Fy_viscous")


ENERGY_COLUMNS = ("time", "kinetic_energy", "moving_wall_power", "wall_viscous_power", "fluid_viscous_power",
                  "pressure_power", "body_force_power", "transport_power")


def _time_table(path: str, name: str, required, text_columns=(), keep=None, hint="") -> dict[str, list]:
    """A table of the run directory (or the file) path named name as {column:
    list}, the text_columns as strings and the others as floats, the rows for
    which keep(header, row) holds (all when None). OutputError when the file is
    missing, lacks a required column, or has a malformed row."""
    if os.path.isdir(path):
        path = os.path.join(path, name)
    if not os.path.isfile(path):
        raise OutputError(f"no {name} at {path}{hint}")
    header, rows = _csv_table(path, required)
    columns: dict[str, list] = {column: [] for column in header}
    for lineno, row in rows:
        if keep is not None and not keep(header, row):
            continue
        try:
            values = [cell if column in text_columns else _number(cell) for column, cell in zip(header, row)]
        except ValueError:
            raise OutputError(f"{path}:{lineno}: a field is not a number") from None
        for column, v in zip(header, values):
            columns[column].append(v)
    return columns


def read_energy_csv(path: str) -> dict[str, list]:
    """energy.csv (the file, or the run directory that holds it) as {column:
    list of floats}, in the file's order. OutputError when the file is
    missing, lacks the columns of ENERGY_COLUMNS, or has a malformed row."""
    return _time_table(path, "energy.csv", ENERGY_COLUMNS, hint=" (run with output.energy_every)")


def read_forces_csv(path: str, body: str | None = None) -> dict[str, list]:
    """forces.csv (the file, or the run directory that holds it) as {column:
    list}, 'body' as strings and the others as floats, in the file's order;
    only the rows of `body` when given. OutputError when the file is missing,
    lacks the columns of FORCE_COLUMNS, or has a malformed row."""
    keep = None if body is None else (lambda header, row: row[header.index("body")] == body)
    return _time_table(path, "forces.csv", FORCE_COLUMNS, text_columns=("body",), keep=keep)
