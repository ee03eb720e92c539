"""onion's Python package: a run's outputs and a sweep's results as arrays with units.

    import onion
    run = onion.Run("runs/collapse")           # a run folder, or its run.h5
    last = run.snapshots[-1]
    r, T = last.gas["r_zone"].to("kpc"), last.gas["T"]

Arrays are unyt arrays in cgs units (`.to("kpc")`, `.to_astropy()`, `.v` for the bare numbers);
the units come from each dataset's `unit` and `to_cgs` attributes (docs/outputs.md).
`onion.plot` draws profiles, every snapshot and shell trajectories.
"""
from .run import Run, Snapshot
from .sweep import Sweep

__all__ = ["Run", "Snapshot", "Sweep"]
