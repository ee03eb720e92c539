"""onion's Python package: runs, cooling curves, parcels and similarity solutions computed in
this process, and a run's outputs and a sweep's results as arrays with units.

    import onion
    run = onion.run("examples/collapse.toml", out="runs/collapse",
                    set={"initial.n_shells": 200})   # or onion.Run("runs/collapse")
    last = run.snapshots[-1]
    r, T = last.gas["r_zone"].to("kpc"), last.gas["T"]

Arrays are unyt arrays in cgs units (`.to("kpc")`, `.to_astropy()`, `.v` for the bare numbers);
the units come from each dataset's `unit` and `to_cgs` attributes (docs/outputs.md).
`onion.plot` draws profiles, every snapshot and shell trajectories.
"""
from .run import Run, Snapshot
from .sweep import Sweep

try:
    from .api import (InputError, NumericalError, cooling_curve, onion_binary, parcel, run,
                      similarity, sweep)
except ImportError as missing:  # built without pybind11: the reader alone
    _why = str(missing)

    def _unavailable(*args, **kwargs):
        raise ImportError(f"onion was built without its extension module onion._onion ({_why})")

    run = cooling_curve = parcel = similarity = sweep = _unavailable

__all__ = ["Run", "Snapshot", "Sweep", "run", "cooling_curve", "parcel", "similarity", "sweep"]
