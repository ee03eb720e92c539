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


# The computations in this process (onion._onion) against the command line's.
import sys  # noqa: E402
import threading  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "tests", "determinism"))
from check import compare_runs  # noqa: E402

POLYTROPE = os.path.join(ROOT, "examples", "polytrope.toml")
# The extension module is not built under the sanitizers (python3 would need their runtime
# preloaded), nor without pybind11: the reader is tested, the computations are skipped.
needs_module = pytest.mark.skipif(
    onion.run.__name__ == "_unavailable",
    reason="onion._onion not built (sanitizer build, or no pybind11-dev)")
SHORT = {"polytrope.relax_time": 0.0, "initial.n_shells": 60, "run.t_end": 5.0}


@needs_module
def test_run_in_process_is_the_command_line_run(tmp_path):
    cli = tmp_path / "cli"
    run_onion("run", POLYTROPE, "--out", str(cli), "--quiet",
              *[a for k, v in SHORT.items() for a in ("--set", f"{k}={v}")])
    here = onion.run(POLYTROPE, out=tmp_path / "here", set=SHORT)
    assert isinstance(here, onion.Run) and here.summary["status"] == "ok"
    assert compare_runs(str(cli), str(tmp_path / "here")) == []
    # A dict over the defaults: the same keys as a file holding them.
    as_dict = onion.run({"initial": {"profile": "tophat", "n_shells": 40}, "run": {"t_end": 2.0}},
                        out=tmp_path / "dict")
    assert as_dict.config["initial"]["profile"] == "tophat" and len(as_dict) >= 2


@needs_module
def test_bad_input_raises_with_the_command_lines_message(tmp_path):
    with pytest.raises(onion.InputError, match=r"gas.gamma=0.5: must be > 1") as caught:
        onion.run(POLYTROPE, out=tmp_path / "bad", set={"gas.gamma": 0.5})
    assert isinstance(caught.value, ValueError) and not (tmp_path / "bad").exists()
    with pytest.raises(onion.InputError, match=r"--T-end 20000: must be in \(0, T-start = 10000\)"):
        onion.parcel(T_start=1e4, T_end=2e4)
    with pytest.raises(TypeError, match="must be a bool, number or string"):
        onion.run({"initial": {"n_shells": [1, 2]}}, out=tmp_path / "list")


def csv_columns(text):
    return onion.api._columns(text)


@needs_module
def test_curves_are_the_command_lines():
    cli = csv_columns(run_onion("cooling-curve", "--T-min", "1e4", "--T-max", "1e8",
                                "--points-per-dex", "10").stdout)
    here = onion.cooling_curve(T_min=1e4, T_max=1e8, points_per_dex=10)
    assert cli.keys() == here.keys() and all(np.array_equal(cli[k], here[k]) for k in cli)
    cli = csv_columns(run_onion("parcel", "--integrator", "cvode", "--T-start", "1e6").stdout)
    here = onion.parcel(integrator="cvode", T_start=1e6)
    assert all(np.array_equal(cli[k], here[k]) for k in cli)
    cli = csv_columns(run_onion("similarity", "--gamma", "1.4").stdout)
    here = onion.similarity(1.4)
    assert all(np.array_equal(cli[k], here[k]) for k in cli)


@needs_module
def test_a_run_releases_the_gil(tmp_path):
    """Python goes on while a run computes: the main thread counts while the run's thread
    is alive (with the GIL held it would not count at all)."""
    worker = threading.Thread(target=onion.run, args=(POLYTROPE,),
                              kwargs={"out": tmp_path / "long",
                                      "set": dict(SHORT, **{"run.t_end": 300.0})})
    worker.start()
    counted = 0
    while worker.is_alive():
        counted += 1
    worker.join()
    assert counted > 1000 and onion.Run(tmp_path / "long").summary["status"] == "ok"


@needs_module
def test_sweep_from_python(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'[sweep]\ninput = "{POLYTROPE}"\n[sweep.set]\n"run.t_end" = 2.0\n'
                     '"polytrope.relax_time" = 0.0\n"initial.n_shells" = 40\n'
                     '[sweep.vary]\n"polytrope.amplitude" = [0.01, 0.02]\n')
    result = onion.sweep(sweep, jobs=2)
    assert list(result.results["status"]) == ["ok", "ok"]
    assert os.path.samefile(result.folder, tmp_path / "s")
    sweep.write_text(sweep.read_text().replace('"run.t_end" = 2.0', '"run.t_end" = -1.0'))
    with pytest.raises(onion.InputError, match="run.t_end"):
        onion.sweep(sweep)
