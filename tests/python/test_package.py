"""The Python package (python/onion) on runs made here: the reader against the file itself,
units against the run's [units], the sweep table, and the plotting helpers (figures saved
beside the test's scratch folder, to be looked at).

Run by CTest (python.package) with ONION set to the onion binary and PYTHONPATH to the
package."""
import os
import subprocess

import h5py
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import onion  # noqa: E402
import onion.plot  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
ONION = os.environ["ONION"]
FIGURES = os.environ.get("ONION_FIGURES")


def run_onion(*argv):
    p = subprocess.run([ONION, *argv], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return p


@pytest.fixture(scope="module")
def collapse(tmp_path_factory):
    """The 1e12 collapse of examples/collapse.toml at 100 zones, to z = 1.5 (cosmic units)."""
    out = tmp_path_factory.mktemp("runs") / "collapse"
    run_onion("run", os.path.join(ROOT, "examples", "collapse.toml"), "--out", str(out), "--quiet",
              "--set", "initial.n_shells=100", "--set", "output.snapshot_every=0.05")
    return out


def test_reader_holds_what_the_file_holds(collapse):
    run = onion.Run(collapse)
    same = onion.Run(collapse / "run.h5")
    assert len(run) == len(same) > 3
    with h5py.File(collapse / "run.h5", "r") as f:
        names = sorted(f["snapshots"])
        assert [s.name for s in run.snapshots] == names
        last = f["snapshots"][names[-1]]["gas"]
        rho = last["rho"]
        np.testing.assert_array_equal(run.snapshots[-1].gas["rho"].v, rho[()] * rho.attrs["to_cgs"])
        assert len(run.history["t"]) == len(f["history"]["t"])
    assert run.summary["status"] == "ok"
    assert run.config["initial"]["n_shells"] == 100
    assert set(run.history["limiter"]) <= {"dyn", "courant", "cool", "vel", "max", "dyn_dark", "acc"}


def test_units_and_positions(collapse):
    run = onion.Run(collapse)
    snap = run.snapshots[-1]
    gas = snap.gas
    assert str(gas["r"].units) == "cm" and str(gas["rho"].units) == "g/cm**3"
    assert str(gas["T"].units) == "K" and str(snap.t.units) == "s"
    # Edges and zones: N + 1 and N values, the zone radius between its edges.
    assert len(gas["r_edge"]) == len(gas["rho"]) + 1
    assert np.all(gas["r_zone"] > gas["r_edge"][:-1]) and np.all(gas["r_zone"] < gas["r_edge"][1:])
    # The mass unit of a cosmic run is M_f (onion's M_sun, 1.98847e33 g).
    m_f = run.config["peak"]["filter_mass"] * 1.98847e33
    with h5py.File(collapse / "run.h5", "r") as f:
        m_code = f["snapshots"][snap.name]["gas"]["m"][()]
    np.testing.assert_allclose(gas["m"].to("g").v, m_code * m_f, rtol=1e-14)
    # Snapshot times agree with the summary's physical time at the end.
    assert snap.t.to("s").v == pytest.approx(run.summary["physical"]["t_s"], rel=1e-12)
    assert snap.z == pytest.approx(run.summary["z"], rel=1e-9)
    # T(r) in K against r in kpc, as the README promises, and astropy's view of the same.
    r_kpc = gas["r_zone"].to("kpc")
    assert 1 < r_kpc.v.max() < 1e4
    assert gas["r_zone"].to_astropy().unit.to_string() == "cm"


def test_a_run_folder_that_is_not_one(tmp_path):
    with pytest.raises(FileNotFoundError, match="no run.h5"):
        onion.Run(tmp_path)
    with pytest.raises(FileNotFoundError, match="no results.csv"):
        onion.Sweep(tmp_path)


def test_sweep_results_as_a_dataframe(tmp_path):
    sweep = tmp_path / "masses.toml"
    sweep.write_text(
        f'[sweep]\ninput = "{os.path.join(ROOT, "examples", "collapse.toml")}"\n'
        '[sweep.vary]\n"peak.filter_mass" = [1e11, 1e12]\n'
        '[sweep.set]\n"initial.n_shells" = 40\n"run.max_steps" = 200\n')
    run_onion("sweep", str(sweep), "--out", str(tmp_path / "out"), "--jobs", "2", "--quiet")
    results = onion.Sweep(tmp_path / "out")
    assert len(results.results) == 2
    assert list(results.results["status"]) == ["ok", "ok"]
    assert len(results.run(results.results["name"][0])) >= 2


def test_plots(collapse):
    run = onion.Run(collapse)
    figures = {
        "profiles": onion.plot.profiles(run.snapshots[-1]),
        "every_snapshot": onion.plot.every_snapshot(run, "T"),
        "shell_trajectories": onion.plot.shell_trajectories(run, every=10),
    }
    for name, fig in figures.items():
        assert fig.axes
        if FIGURES:
            os.makedirs(FIGURES, exist_ok=True)
            fig.savefig(os.path.join(FIGURES, f"{name}.png"), dpi=90)


def test_tutorial_notebook(tmp_path):
    """examples/tutorial.ipynb runs from start to end (nbclient, Debian's python3 kernel)."""
    nbclient = pytest.importorskip("nbclient")
    nbformat = pytest.importorskip("nbformat")
    notebook = nbformat.read(os.path.join(ROOT, "examples", "tutorial.ipynb"), as_version=4)
    os.environ.update(ONION_REPO=os.path.abspath(ROOT), ONION_TUTORIAL_OUT=str(tmp_path))
    nbclient.NotebookClient(notebook, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": os.path.join(ROOT, "examples")}}).execute()
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert sum(o.output_type == "display_data" for o in outputs) >= 3  # the figures
    if FIGURES:
        nbformat.write(notebook, os.path.join(FIGURES, "tutorial.ipynb"))
