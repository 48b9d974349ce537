"""Bad input and faults in ``sph``: one line naming the problem, the documented exit status,
nothing stale or half-written left behind (README, "Exit status and errors").

Reference: the CLI contract, exit 0 (done), 2 (invalid input, nothing computed), 3 (numerical
trouble: last_good.h5 and the summary kept), 130 (SIGINT: checkpoint and summary written).
Each case is a row: the command, the expected status, a phrase the one-line message must
contain, and what must not exist afterwards. The runs are tiny (a 1D tube of 40+5 particles,
a 300-particle impact) so the table costs seconds.
"""
import json
import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from sph.cli import main

TINY_SOD = ["--set", "initial_conditions.parameters.n_left=40", "--set", "stop.t_end=0.01"]
TINY_IMPACT = ["--set", "impact.n_target=300", "--set", "stop.t_end=1.0"]


def _run_cli(argv, capsys):
    status = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    return status, err


@pytest.fixture(scope="module")
def finished_sod(tmp_path_factory):
    """A finished tiny sod run (its directory holds a run)."""
    out = str(tmp_path_factory.mktemp("sod") / "run")
    assert main(["run", "sod", "-o", out] + TINY_SOD) == 0
    return out


# -- the table: argv (with {run} for a finished run dir, {tmp} for a fresh folder), expected
#    status, phrase of the message, paths (relative to tmp) that must not exist afterwards ----
SCENE_CASES = [
    ("t_end inf", ["run", "sod", "-o", "{tmp}/x", "--set", "stop.t_end=.inf"], 2,
     "stop.t_end: value inf is not a finite number", ["x"]),
    ("gamma nan", ["run", "sod", "-o", "{tmp}/x", "--set", "materials.gas.gamma=.nan"], 2,
     "materials.gas.gamma: value nan is not a finite number", ["x"]),
    ("pressure inf", ["run", "sod", "-o", "{tmp}/x", "--set",
                      "initial_conditions.parameters.left.pressure=.inf"], 2,
     "left.pressure: value inf is not a finite number", ["x"]),
    ("speed nan", ["run", "impact", "-o", "{tmp}/x", "--set", "impact.speed=.nan"], 2,
     "impact.speed: value nan is not a finite number", ["x"]),
    ("speed inf", ["run", "impact", "-o", "{tmp}/x", "--set", "impact.speed=.inf"], 2,
     "impact.speed: value inf is not a finite number", ["x"]),
    ("radius 1e400", ["run", "impact", "-o", "{tmp}/x", "--set", "impact.target_radius=1e400"], 2,
     "impact.target_radius: value inf is not a finite number", ["x"]),
    ("speed 1e6", ["run", "impact", "-o", "{tmp}/x", "--set", "impact.speed=1e6"], 2,
     "impact.speed: value 1000000.0 is invalid: at most 100000 m/s", ["x"]),
    ("speed 1e9", ["run", "impact", "-o", "{tmp}/x", "--set", "impact.speed=1e9"], 2,
     "at most 100000 m/s", ["x"]),
    ("unknown key", ["run", "sod", "-o", "{tmp}/x", "--set", "stop.nonsense=1"], 2,
     "scene key stop", ["x"]),
    ("no scene", ["run", "-o", "{tmp}/x"], 2, "give a SCENE", ["x"]),
    ("resume no dir", ["run", "--resume", "{tmp}/nowhere"], 2, "scene.yaml not found",
     ["nowhere"]),
]

RUN_DIR_CASES = [
    ("stale directory", ["run", "sod", "-o", "{run}"] + TINY_SOD, 2,
     "holds a run (scene 'sod'); give --overwrite", []),
    ("resume without checkpoint", ["run", "--resume", "{run}"], 2,
     "checkpoint.npz: no such file", []),
    ("resume other scene", ["run", "impact", "--resume", "{run}"], 2,
     "holds a run of scene 'sod', not of 'impact'", []),
]


@pytest.mark.parametrize("label, argv, status, phrase, absent", SCENE_CASES,
                         ids=[c[0] for c in SCENE_CASES])
def test_invalid_scene_values(tmp_path, capsys, label, argv, status, phrase, absent):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    got, err = _run_cli(argv, capsys)
    assert got == status
    assert len(err) == 1 and phrase in err[0], err
    for rel in absent:
        assert not os.path.exists(tmp_path / rel), rel


@pytest.mark.parametrize("label, argv, status, phrase, absent", RUN_DIR_CASES,
                         ids=[c[0] for c in RUN_DIR_CASES])
def test_run_directory_belongs_to_one_run(finished_sod, capsys, label, argv, status, phrase,
                                          absent):
    before = sorted(os.listdir(finished_sod))
    argv = [a.replace("{run}", finished_sod) for a in argv]
    got, err = _run_cli(argv, capsys)
    assert got == status
    assert len(err) == 1 and phrase in err[0], err
    assert sorted(os.listdir(finished_sod)) == before      # nothing added, nothing removed


def test_overwrite_empties_the_old_run(tmp_path, capsys):
    out = str(tmp_path / "run")
    assert main(["run", "impact", "-o", out, "--set", "stop.max_steps=2"] + TINY_IMPACT) == 0
    os.makedirs(os.path.join(out, "handoff"))                # a later stage's output
    assert main(["run", "sod", "-o", out, "--overwrite"] + TINY_SOD) == 0
    assert not os.path.exists(os.path.join(out, "handoff"))
    with h5py.File(os.path.join(out, "snapshot_0000.h5")) as f:
        assert int(f.attrs["dim"]) == 1                       # no 3D snapshot left beside it
    assert json.load(open(os.path.join(out, "run.json")))["scene"] == "sod"


def test_non_run_directory_is_never_emptied(tmp_path, capsys):
    keep = tmp_path / "notes.txt"
    keep.write_text("mine")
    status, err = _run_cli(["run", "sod", "-o", str(tmp_path), "--overwrite"] + TINY_SOD, capsys)
    assert status == 2 and "holds no run" in err[0]
    assert keep.read_text() == "mine"


def test_resume_refuses_another_runs_checkpoint(tmp_path, capsys):
    a, b = str(tmp_path / "a"), str(tmp_path / "b")
    common = ["--set", "output.checkpoint_interval_steps=5", "--set", "stop.max_steps=6",
              "--set", "stop.t_end=1"]
    assert main(["run", "sod", "-o", a] + TINY_SOD + common) == 0
    assert main(["run", "sod", "-o", b] + TINY_SOD + common
                + ["--set", "artificial_viscosity.alpha=0.5"]) == 0
    os.replace(os.path.join(b, "checkpoint.npz"), os.path.join(a, "checkpoint.npz"))
    status, err = _run_cli(["run", "--resume", a], capsys)
    assert status == 2 and "belongs to another run" in err[0]


def test_truncated_checkpoint(tmp_path, capsys):
    out = str(tmp_path / "run")
    assert main(["run", "sod", "-o", out, "--set", "output.checkpoint_interval_steps=5",
                 "--set", "stop.max_steps=6"] + TINY_SOD + ["--set", "stop.t_end=1"]) == 0
    path = os.path.join(out, "checkpoint.npz")
    data = open(path, "rb").read()
    open(path, "wb").write(data[: len(data) // 3])
    status, err = _run_cli(["run", "--resume", out], capsys)
    assert status == 2 and "not a readable checkpoint" in err[0], err


# -- sph inspect / sph plot on bad files ------------------------------------------------------
def _good_snapshot(finished_sod):
    return os.path.join(finished_sod, "final.h5")


def _damaged(tmp_path, finished_sod, how):
    path = str(tmp_path / f"{how}.h5")
    good = open(_good_snapshot(finished_sod), "rb").read()
    if how == "text":
        open(path, "w").write("time,x\n0,1\n")
    elif how == "empty":
        open(path, "wb").close()
    elif how == "truncated":
        open(path, "wb").write(good[:2000])
    elif how == "corrupted":
        bad = bytearray(good)
        bad[0:8] = b"garbage!"
        open(path, "wb").write(bytes(bad))
    else:
        open(path, "wb").write(good)
        with h5py.File(path, "r+") as f:
            g = f["particles"]
            if how == "zero_particles":
                for name in list(g):
                    shape = (0,) + g[name].shape[1:]
                    dtype = g[name].dtype
                    del g[name]
                    g.create_dataset(name, shape=shape, dtype=dtype)
            elif how == "missing_dataset":
                del g["density"]
            elif how == "length_mismatch":
                density = g["density"][()]
                del g["density"]
                g.create_dataset("density", data=density[:-3])
    return path


@pytest.mark.parametrize("how, phrase", [
    ("text", "not a readable HDF5 snapshot"), ("empty", "not a readable HDF5 snapshot"),
    ("truncated", "not a readable HDF5 snapshot"), ("corrupted", "not a readable HDF5 snapshot"),
    ("zero_particles", "holds zero particles"), ("missing_dataset", "particles/density is missing"),
    ("length_mismatch", "particles/density has 42 rows, particles/mass 45"),
    ("missing", "no such file")])
def test_inspect_bad_files(tmp_path, capsys, finished_sod, how, phrase):
    path = str(tmp_path / "missing.h5") if how == "missing" else _damaged(tmp_path, finished_sod, how)
    status, err = _run_cli(["inspect", path], capsys)
    assert status == 2
    assert len(err) == 1 and phrase in err[0] and path in err[0], err


def test_plot_bad_requests(tmp_path, capsys, finished_sod):
    status, err = _run_cli(["plot", _good_snapshot(finished_sod), "--field", "colour",
                            "-o", str(tmp_path / "x.png")], capsys)
    assert status == 2 and "unknown field 'colour'" in err[0]
    status, err = _run_cli(["plot", _good_snapshot(finished_sod), "-o",
                            str(tmp_path / "no" / "x.png")], capsys)
    assert status == 2 and "does not exist" in err[0]
    assert not (tmp_path / "no").exists()


def test_initial_conditions_file_with_nan(tmp_path, capsys, finished_sod):
    path = str(tmp_path / "ic.h5")
    open(path, "wb").write(open(_good_snapshot(finished_sod), "rb").read())
    with h5py.File(path, "r+") as f:
        v = f["particles/velocity"][()]
        v[7, 0] = np.nan
        f["particles/velocity"][...] = v
        ids = f["particles/id"][()]
    status, err = _run_cli(["run", "sod", "-o", str(tmp_path / "x"), "--set",
                            f"initial_conditions={path}"], capsys)
    assert status == 2
    assert f"particles/velocity is not finite for 1 particle(s), first index 7 (id {ids[7]})" in err[0]
    assert not (tmp_path / "x").exists()


# -- numerical trouble: exit 3, named particle, the last good state with its own time ----------
def test_neighbour_overflow_at_t0_is_exit_3(tmp_path, capsys):
    out = str(tmp_path / "run")
    status, err = _run_cli(["run", "impact", "-o", out, "--set", "smoothing.max_neighbours=8"]
                           + TINY_IMPACT, capsys)
    assert status == 3
    summary = json.load(open(os.path.join(out, "summary.json")))
    text = summary["termination"]
    assert text.startswith("unstable: neighbour overflow: particle") and "step 0" in text
    assert "position [" in text and "material target" in text
    assert not os.path.exists(os.path.join(out, "final.h5"))


def test_last_good_has_its_own_time(tmp_path, capsys):
    # dt_min above the first step: the step collapses on step 0, so the last good state is
    # the initial one, at exactly t = 0 (the old stamp was sim.time - sim.dt < 0)
    out = str(tmp_path / "run")
    status, _ = _run_cli(["run", "sod", "-o", out, "--set", "time.dt_min=1.0"] + TINY_SOD, capsys)
    assert status == 3
    with h5py.File(os.path.join(out, "last_good.h5")) as f:
        assert f.attrs["time"] == 0.0 and int(f.attrs["step"]) == 0


# -- tunnelling: the displacement limiter couples a fast projectile -----------------------------
def test_displacement_limiter_unit():
    from sph.integrator import HYDRO_LIMITERS, hydro_time_step
    # one particle at 1e6 m/s with no pair (signal speed 0): dt = C h / |v| exactly
    h = np.array([2.0])
    dt, which, i = hydro_time_step(h, np.zeros(1), np.zeros(1), np.array([[1e6, 0.0, 0.0]]),
                                   np.zeros((1, 3)), np.ones(1), np.zeros(1), 0.3, 0.25, 0.3)
    assert HYDRO_LIMITERS[which] == "displacement" and i == 0
    assert dt == pytest.approx(0.3 * 2.0 / 1e6, rel=1e-15)


def test_fast_projectile_does_not_tunnel(tmp_path):
    # 50 km/s (inside the accepted range): before contact only the displacement limiter
    # stops the projectile from stepping over the target; with it the shock couples and the
    # target moves at km/s (the old code left it at 6e-4 m/s at 1e6 m/s)
    out = str(tmp_path / "run")
    assert main(["run", "impact", "-o", out, "--set", "impact.speed=5e4", "--set",
                 "impact.n_target=300", "--set", "stop.max_steps=400", "--set",
                 "output.snapshots=false"]) in (0, 3)
    summary = json.load(open(os.path.join(out, "summary.json")))
    assert summary["time_step_limiters"].get("displacement", 0) > 0
    from sph.io.snapshot import read_snapshot
    path = os.path.join(out, "final.h5")
    if not os.path.exists(path):
        path = os.path.join(out, "last_good.h5")
    p, _ = read_snapshot(path, check_values=False)
    target = p.material_id == 0
    assert np.linalg.norm(p.velocity[target], axis=1).max() > 1e3


# -- SIGINT ----------------------------------------------------------------------------------------
def test_sigint_writes_checkpoint_and_summary_then_resumes(tmp_path):
    out = str(tmp_path / "run")
    cmd = [sys.executable, "-m", "sph.cli", "run", "sod", "-o", out, "--set", "stop.t_end=50",
           "--set", "output.snapshots=false", "--set", "output.diagnostics_interval_steps=1",
           "--set", "initial_conditions.parameters.n_left=40"]
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    diag = os.path.join(out, "diagnostics.csv")
    deadline = time.time() + 120
    while time.time() < deadline:
        if os.path.exists(diag) and sum(1 for _ in open(diag)) > 20:
            break
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err.decode()[-2000:]
    assert b"Traceback" not in err
    summary = json.load(open(os.path.join(out, "summary.json")))
    assert summary["termination"] == "interrupted"
    assert os.path.exists(os.path.join(out, "checkpoint.npz"))
    assert not os.path.exists(os.path.join(out, "final.h5"))
    t_stop = summary["t_end"]
    # the resume continues from the interrupt, to a t_end just beyond it
    assert main(["run", "--resume", out, "--set", f"stop.t_end={t_stop * 1.01 + 1e-3}"]) == 0
    resumed = json.load(open(os.path.join(out, "summary.json")))
    assert resumed["segments"] == 2 and resumed["steps"] > summary["steps"]
    assert resumed["wall_time_s"] > resumed["wall_time_this_segment_s"]
