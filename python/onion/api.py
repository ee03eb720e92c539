"""onion's computations from Python, in this process (the extension module onion._onion):
run, cooling_curve, parcel and similarity; and sweep, which runs `onion sweep`.

Bad input raises onion.InputError (a ValueError), a failed run onion.NumericalError (a
RuntimeError), each with the one-line message of the command line."""
import csv
import io
import json
import os
import shutil
import subprocess
import tomllib

import numpy as np

from . import _onion
from .run import Run
from .sweep import Sweep

InputError = _onion.InputError
NumericalError = _onion.NumericalError


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    raise TypeError(f"onion: a key's value must be a bool, number or string, not {value!r}")


def _settings(config, set):
    """The input file (or "" for the defaults) and the section.key=value overrides: `config`
    is a path or a dict {section: {key: value}}, `set` a dict {"section.key": value}."""
    sets = []
    if isinstance(config, dict):
        for section, keys in config.items():
            for key, value in keys.items():
                sets.append(f"{section}.{key}={_toml_value(value)}")
        path = ""
    else:
        path = "" if config is None else os.fspath(config)
    for name, value in (set or {}).items():
        sets.append(f"{name}={_toml_value(value)}")
    return path, sets


def _columns(text):
    """CSV text with '#' comment lines as {column: array}."""
    rows = [line for line in text.splitlines() if line and not line.startswith("#")]
    reader = csv.reader(rows)
    header = next(reader)
    values = np.array([[float(x) for x in row] for row in reader])
    return {name: values[:, k] for k, name in enumerate(header)}


def run(config, out, set=None, progress=False):
    """Runs `config` (an input file, or a dict {section: {key: value}} over the defaults) with
    `set` ({"section.key": value}) into the folder `out`, as `onion run` does; returns its Run.
    The GIL is released while it runs."""
    path, sets = _settings(config, set)
    _onion.run(path, os.fspath(out), sets, progress)
    return Run(out)


def cooling_curve(n_H=1.0, z=0.0, T_min=1e3, T_max=1e9, points_per_dex=100.0, config=None,
                  set=None):
    """`onion cooling-curve`: rates, abundances and mu against T (K) at n_H (cm^-3), per
    column as in its CSV (docs/physics.md), with the [cooling] and [gas] keys of `config`."""
    path, sets = _settings(config, set)
    return _columns(_onion.cooling_curve(path, sets, n_H, z, T_min, T_max, points_per_dex))


def parcel(n_H=1.0, T_start=1e6, T_end=1.1e4, t_stop=0.0, integrator="explicit", dt=0.01,
           rtol=1e-6, atol=1e-8, mode="isochoric", z=0.0, config=None, set=None):
    """`onion parcel`: one gas parcel cooled by an energy integrator; columns t (s), T (K),
    u (erg/g), rho (g/cm^3), t_cool (s), e_rad and work (erg/g)."""
    path, sets = _settings(config, set)
    return _columns(_onion.parcel(path, sets, n_H, T_start, T_end, t_stop, integrator, dt, rtol,
                                  atol, mode, z))


def similarity(gamma=5.0 / 3.0):
    """Bertschinger's self-similar shocked infall: lambda, V, D, P, M (TW95 Figs 3-4)."""
    return _columns(_onion.similarity(gamma))


def onion_binary():
    """The onion program beside this package: $ONION, or on PATH, or where `cmake --install`
    put it (P/bin beside P/lib/python3/dist-packages), or in the build tree."""
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.environ.get("ONION"), shutil.which("onion"),
                  os.path.join(here, "..", "..", "..", "..", "bin", "onion"),
                  os.path.join(here, "..", "..", "onion")]
    for candidate in candidates:
        if candidate and os.access(candidate, os.X_OK) and not os.path.isdir(candidate):
            return os.path.abspath(candidate)
    raise FileNotFoundError("onion: no onion program found (set ONION to its path)")


def _default_out(file):
    """[sweep] out of the sweep file, relative to it, or its stem beside it."""
    with open(file, "rb") as f:
        out = tomllib.load(f).get("sweep", {}).get("out")
    here = os.path.dirname(os.path.abspath(file))
    return os.path.join(here, out) if out else os.path.splitext(os.path.abspath(file))[0]


def sweep(file, out=None, jobs=None, retry_failed=False):
    """Runs `onion sweep FILE` (its runs are processes of their own) and returns its Sweep:
    `.results`, the table as a pandas DataFrame. Raises InputError for a bad sweep file and
    NumericalError if a run failed."""
    argv = [onion_binary(), "sweep", os.fspath(file), "--quiet"]
    if out is not None:
        argv += ["--out", os.fspath(out)]
    if jobs is not None:
        argv += ["--jobs", str(jobs)]
    if retry_failed:
        argv.append("--retry-failed")
    p = subprocess.run(argv, capture_output=True, text=True)
    message = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
    if p.returncode == 2:
        raise InputError(message.removeprefix("onion: error: "))
    folder = out if out is not None else _default_out(file)
    if p.returncode == 1:
        raise NumericalError(f"a run of the sweep failed (results in {folder}): {message}")
    if p.returncode != 0:
        raise RuntimeError(f"onion sweep: exit {p.returncode}: {message}")
    return Sweep(folder)
