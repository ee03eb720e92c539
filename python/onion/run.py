"""The reader of one run's outputs: DIR/run.h5 (finished, or an index during a run) and
DIR/summary.json."""
import json
import os
import tomllib

import h5py
import numpy as np
import unyt


def _with_unit(dataset):
    """The dataset's values in its cgs unit, or bare numbers where it has none (files written
    before the unit attributes)."""
    values = dataset[()]
    unit = dataset.attrs.get("unit")
    if unit is None:
        return values
    return unyt.unyt_array(values * dataset.attrs["to_cgs"], unit or "dimensionless")


def _code_names(dataset):
    """The names of an integer code column ("0:dyn 1:courant ..."), by code."""
    pairs = (item.split(":", 1) for item in dataset.attrs["codes"].split())
    return {int(code): name for code, name in pairs}


def _zone_radius(edges):
    """The radius that halves each zone's volume, ((r_in^3 + r_out^3) / 2)^(1/3)."""
    return (0.5 * (edges[:-1] ** 3 + edges[1:] ** 3)) ** (1.0 / 3.0)


class Snapshot:
    """One snapshot: `t` (s), `t_code`, `z` (None without a cosmological clock), and `gas` and
    `dark` (None if the run has none), dicts of arrays: gas edges (`r`, `v`, `m`; `r_edge` is
    `r`) and zones (`dm`, `rho`, `u`, `p`, `q`, `T`, `id`; `r_zone`, the radius halving the
    zone's volume), dark shells (`r`, `v`, `m`, `m_int`, `id`)."""

    def __init__(self, run, name):
        self._run, self.name = run, name
        self._groups = None
        with run._open() as f:
            group = f["snapshots"][name]
            self.t_code = float(group.attrs["t"])
            self.z = float(group.attrs["z"]) if "z" in group.attrs else None
        self.t = unyt.unyt_quantity(self.t_code * run._time_to_s, "s")

    def _load(self):
        if self._groups is None:
            groups = {}
            with self._run._open() as f:
                group = f["snapshots"][self.name]
                for kind in group:
                    groups[kind] = {field: _with_unit(group[kind][field]) for field in group[kind]}
            gas = groups.get("gas")
            if gas is not None and "r" in gas:
                gas["r_edge"] = gas["r"]
                gas["r_zone"] = _zone_radius(gas["r"])
            self._groups = groups
        return self._groups

    @property
    def gas(self):
        return self._load().get("gas")

    @property
    def dark(self):
        return self._load().get("dark")

    def __repr__(self):
        z = f", z = {self.z:.4g}" if self.z is not None else ""
        return f"Snapshot({self.name}: t = {self.t:.4g}{z})"


class Run:
    """A run's outputs. `path` is its folder or its run.h5. `config` (the resolved input, a
    dict), `summary` (summary.json, None before the run has ended), `history` and `shells`
    (dicts of arrays; the history's `limiter` as the names of the criteria), `snapshots` (a
    list of Snapshot, whose arrays are read when first asked for) and `times` (s)."""

    def __init__(self, path):
        path = os.fspath(path)
        self.file = path if path.endswith(".h5") else os.path.join(path, "run.h5")
        self.folder = os.path.dirname(os.path.abspath(self.file))
        if not os.path.exists(self.file):
            raise FileNotFoundError(f"{self.file}: no run.h5 (is {path} an onion run folder?)")
        with self._open() as f:
            self.config = tomllib.loads(f["config"][()].decode())
            self.layout = f.attrs.get("layout", "")
            history = f["history"]
            self._time_to_s = float(history["t"].attrs["to_cgs"]) if "to_cgs" in history["t"].attrs else 1.0
            self.history = {}
            for name in history:
                if "codes" in history[name].attrs:
                    names = _code_names(history[name])
                    self.history[name] = np.array([names[int(c)] for c in history[name][()]])
                else:
                    self.history[name] = _with_unit(history[name])
            self.shells = {name: _with_unit(f["shells"][name]) for name in f.get("shells", {})}
            names = sorted(f["snapshots"])
        summary = os.path.join(self.folder, "summary.json")
        self.summary = None
        if os.path.exists(summary):
            with open(summary) as s:
                self.summary = json.load(s)
        self.snapshots = [Snapshot(self, name) for name in names]

    def _open(self):
        return h5py.File(self.file, "r")

    @property
    def times(self):
        return unyt.unyt_array([s.t.v for s in self.snapshots], "s")

    def __len__(self):
        return len(self.snapshots)

    def __repr__(self):
        status = self.summary["status"] if self.summary else "running or killed"
        return f"Run({self.folder}: {len(self.snapshots)} snapshots, {status})"
