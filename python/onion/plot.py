"""Figures of a run, in physical units: the profiles of one snapshot, one field at every
snapshot, and the trajectories of gas zones. Each returns its matplotlib Figure."""
import matplotlib.pyplot as plt
import numpy as np

_LOG = {"rho", "p", "T", "u", "q"}
_LABELS = {"rho": "density", "p": "pressure", "T": "temperature", "u": "specific energy",
           "v": "velocity", "q": "artificial viscosity", "m": "enclosed mass"}


def _log_scale(ax, values):
    """Log y, down to 1e-6 of the largest value: cold gas (T near 0 before its shock) would
    otherwise squash every other profile to the top of the panel."""
    positive = np.asarray(values)[np.asarray(values) > 0]
    if positive.size:
        ax.set_yscale("log")
        ax.set_ylim(bottom=max(positive.min(), 1e-6 * positive.max()))


def _radius(snapshot, field, r_unit):
    gas = snapshot.gas
    edge = len(gas[field]) == len(gas["r"])
    return (gas["r_edge"] if edge else gas["r_zone"]).to(r_unit)


def _axis_label(name, values):
    unit = getattr(values, "units", None)
    text = _LABELS.get(name, name)
    return f"{text} [{unit}]" if unit is not None and str(unit) != "dimensionless" else text


def profiles(snapshot, fields=("rho", "T", "v", "p"), r_unit="kpc"):
    """The gas fields of one snapshot against radius (zone fields at r_zone, edge fields at
    the edges), one panel each."""
    fig, axes = plt.subplots(1, len(fields), figsize=(3.6 * len(fields), 3.2), squeeze=False)
    for ax, name in zip(axes[0], fields):
        values = snapshot.gas[name]
        ax.plot(_radius(snapshot, name, r_unit).v, np.asarray(values), lw=1)
        ax.set_xscale("log")
        if name in _LOG:
            _log_scale(ax, values)
        ax.set_xlabel(f"r [{r_unit}]")
        ax.set_ylabel(_axis_label(name, values))
    fig.suptitle(f"{snapshot!r}", fontsize=9)
    fig.tight_layout()
    return fig


def every_snapshot(run, field="T", r_unit="kpc", cmap="viridis"):
    """One gas field at every snapshot against radius, coloured by time."""
    fig, ax = plt.subplots(figsize=(5.5, 4))
    colours = plt.get_cmap(cmap)(np.linspace(0, 1, max(len(run.snapshots), 2)))
    for snapshot, colour in zip(run.snapshots, colours):
        values = snapshot.gas[field]
        ax.plot(_radius(snapshot, field, r_unit).v, np.asarray(values), color=colour, lw=0.8)
    ax.set_xscale("log")
    if field in _LOG:
        _log_scale(ax, np.concatenate([np.asarray(s.gas[field]) for s in run.snapshots]))
    ax.set_xlabel(f"r [{r_unit}]")
    ax.set_ylabel(_axis_label(field, run.snapshots[0].gas[field]))
    mappable = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(run.times[0].to("Gyr").v,
                                                                   run.times[-1].to("Gyr").v))
    fig.colorbar(mappable, ax=ax, label="t [Gyr]")
    fig.tight_layout()
    return fig


def shell_trajectories(run, every=10, r_unit="kpc", t_unit="Gyr"):
    """r_zone of every `every`-th gas zone (by its id at t = 0) against time, over the
    snapshots in which it is still in the gas."""
    tracks = {}
    for snapshot in run.snapshots:
        gas = snapshot.gas
        ids = np.asarray(gas["id"]).astype(int)
        r = gas["r_zone"].to(r_unit).v
        t = snapshot.t.to(t_unit).v
        for k in np.flatnonzero(ids % every == 0):
            tracks.setdefault(ids[k], []).append((t, r[k]))
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for zone_id in sorted(tracks):
        t, r = np.array(tracks[zone_id]).T
        ax.plot(t, r, lw=0.7, color="k")
    ax.set_yscale("log")
    ax.set_xlabel(f"t [{t_unit}]")
    ax.set_ylabel(f"r [{r_unit}]")
    ax.set_title(f"every {every}th gas zone", fontsize=9)
    fig.tight_layout()
    return fig
