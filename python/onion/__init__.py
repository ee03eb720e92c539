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
    from . import _onion  # noqa: F401 (the extension module, if it was built)
except ImportError:
    _onion = None

if _onion is not None:
    from .api import (InputError, NumericalError, cooling_curve, onion_binary, parcel, run,
                      similarity, sweep)
else:
    def _unavailable(*args, **kwargs):
        import os
        raise ImportError(f"onion: no extension module onion._onion in {os.path.dirname(__file__)}: "
                          "it is built where pybind11-dev and python3-dev are installed, and not "
                          "under the sanitizers; the reader (onion.Run, onion.Sweep) works without")

    run = cooling_curve = parcel = similarity = sweep = _unavailable

__all__ = ["Run", "Snapshot", "Sweep", "run", "cooling_curve", "parcel", "similarity", "sweep"]
