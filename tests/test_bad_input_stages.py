"""Bad input and faults in `handoff`, `reaccumulate` and the workflow config: one table.

Each row: what is run (a CLI in-process, or a Snakemake dry run), the exit status the
contract promises (0 ok, 2 invalid input with nothing computed, 3 numerical trouble), a
phrase the one-line message must contain, and the paths that must not be left on disk. The
states are tiny synthetic snapshots (56 particles), so the whole table runs in seconds plus
one Snakemake dry run per workflow row.
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import rebound

from handoff.cli import main as handoff_main
from handoff.synthetic import lattice_sphere, write_snapshot
from reaccumulation.cli import main as reaccumulate_main

REPO = Path(__file__).resolve().parents[1]
WORKFLOWS = REPO / "workflows"
BIN = Path(sys.executable).parent
SNAKEMAKE = shutil.which("snakemake", path=str(BIN)) or shutil.which("snakemake")
sys.path.insert(0, str(WORKFLOWS))
import config_checks  # noqa: E402


# --- synthetic inputs ------------------------------------------------------------------------

def _arrays():
    """A 56-particle lattice ball (radius 1 km, spacing 400 m), at rest, ids 1000...."""
    x = lattice_sphere(1.0e3, 400.0)
    n = x.shape[0]
    return {"position": x, "velocity": np.zeros((n, 3)), "mass": np.full(n, 1.7e11),
            "density": np.full(n, 2700.0), "ids": 1000 + np.arange(n)}


def snapshot(tmp, name="s.h5", edit=None, **kw):
    a = _arrays()
    if edit:
        edit(a)
    path = tmp / name
    write_snapshot(path, a["position"], a["velocity"], a["mass"], a["density"], ids=a["ids"],
                   **kw)
    return path


def rewrite_field(path, field, values):
    with h5py.File(path, "a") as f:
        del f["particles"][field]
        f["particles"].create_dataset(field, data=values)


def set_velocity_nan(a):
    a["velocity"][5, 1] = np.nan


def set_mass_negative(a):
    a["mass"][3] = -1.0


def set_density_inf(a):
    a["density"][7] = np.inf


def summary(tmp, **fields):
    (tmp / "summary.json").write_text(json.dumps(fields))


def handoff_dir(tmp):
    """A good handoff of the lattice ball in tmp/h."""
    snap = snapshot(tmp)
    assert handoff_main([str(snap), "-o", str(tmp / "h"), "-q"]) == 0
    return tmp / "h"


def edit_json(path, **changes):
    meta = json.loads(path.read_text())
    meta.update(changes)
    path.write_text(json.dumps(meta))


def nan_velocity_in_handoff_bin(h):
    sim = rebound.Simulation(str(h / "handoff.bin"))
    sim.particles[4].vy = float("nan")
    sim.save_to_file(str(h / "handoff.bin"), delete_file=True)


# --- the table: handoff ----------------------------------------------------------------------
# setup(tmp) -> argv (after `handoff`); expected exit status; phrase; paths (relative to tmp)
# that must not exist afterwards

HANDOFF_CASES = {
    "nan_velocity": (lambda t: [snapshot(t, edit=set_velocity_nan), "-o", t / "out"], 2,
                     "particles/velocity of particle 5 (id 1005)", ["out"]),
    "negative_mass": (lambda t: [snapshot(t, edit=set_mass_negative), "-o", t / "out"], 2,
                      "particles/mass of particle 3 (id 1003)", ["out"]),
    "inf_density": (lambda t: [snapshot(t, edit=set_density_inf), "-o", t / "out"], 2,
                    "particles/density of particle 7 (id 1007)", ["out"]),
    "zero_smoothing_length": (
        lambda t: [snapshot(t, smoothing_length=np.r_[np.ones(10), 0.0, np.ones(45)]),
                   "-o", t / "out"], 2, "particles/smoothing_length of particle 10", ["out"]),
    "nan_damage": (lambda t: [snapshot(t, damage=np.r_[np.zeros(20), np.nan, np.zeros(35)]),
                              "-o", t / "out"], 2, "particles/damage of particle 20", ["out"]),
    "position_2d": (lambda t: [_rewrite(snapshot(t), "position", np.zeros((56, 2))),
                               "-o", t / "out"], 2, "particles/position has shape (56, 2)",
                    ["out"]),
    "rows_differ": (lambda t: [_rewrite(snapshot(t), "density", np.full(55, 2700.0)),
                               "-o", t / "out"], 2, "particles/density has shape (55,)",
                    ["out"]),
    "duplicate_ids": (lambda t: [_rewrite(snapshot(t), "id", np.r_[np.arange(55), 3]),
                                 "-o", t / "out"], 2, "id 3 at particles 3 and 55", ["out"]),
    "nan_vaporisation_energy": (
        lambda t: [snapshot(t, materials=[{"name": "x", "rho0": 2700.0,
                                           "vaporisation_energy": float("nan")}]),
                   "-o", t / "out"], 2, "attribute vaporisation_energy", ["out"]),
    "missing_file": (lambda t: [t / "nope.h5", "-o", t / "out"], 2, "nope.h5: no such file",
                     ["out"]),
    "not_hdf5": (lambda t: [_junk(t / "junk.h5"), "-o", t / "deep" / "er" / "out"], 2,
                 "junk.h5: cannot be read as HDF5", ["deep"]),
    "nan_option": (lambda t: [snapshot(t), "-o", t / "out", "--link-factor", "nan"], 2,
                   "--link-factor", ["out"]),
    "inf_option": (lambda t: [snapshot(t), "-o", t / "out", "--damage-threshold", "inf"], 2,
                   "--damage-threshold", ["out"]),
    "fragment_seed_without_fragments": (
        lambda t: [snapshot(t), "-o", t / "out", "--seed", "fragment"], 2, "--fragments",
        ["out"]),
    "output_is_a_file": (lambda t: [snapshot(t), "-o", _junk(t / "out")], 2,
                         "is not a directory", []),
}


def _rewrite(path, field, values):
    rewrite_field(path, field, values)
    return path


def _junk(path):
    path.write_text("not HDF5\n")
    return path


@pytest.mark.parametrize("case", sorted(HANDOFF_CASES))
def test_handoff_bad_input(tmp_path, capsys, case):
    setup, status, phrase, absent = HANDOFF_CASES[case]
    argv = [str(a) for a in setup(tmp_path)]
    assert handoff_main(argv + ["-q"]) == status
    err = capsys.readouterr().err.strip()
    assert phrase in err and err.count("\n") == 0 and "Traceback" not in err, err
    for rel in absent:
        assert not (tmp_path / rel).exists(), rel
    assert not list(tmp_path.glob("**/*.partial")), "temporary output folder left behind"


def test_handoff_write_failure_leaves_nothing_and_keeps_an_earlier_output(tmp_path, capsys,
                                                                          monkeypatch):
    import handoff.core
    snap = snapshot(tmp_path)
    # an earlier, good handoff in `out`: a failed rerun must neither mix with it nor
    # delete it
    assert handoff_main([str(snap), "-o", str(tmp_path / "out"), "-q"]) == 0
    before = {p.name: p.read_bytes() for p in (tmp_path / "out").iterdir()}

    def disk_full(path, *args):
        raise OSError(28, "No space left on device", str(path))
    monkeypatch.setattr(handoff.core, "write_bodies", disk_full)
    for target in ("out", "new/out"):
        assert handoff_main([str(snap), "-o", str(tmp_path / target), "-q"]) == 2
        err = capsys.readouterr().err
        assert "bodies.h5: No space left on device" in err and "Traceback" not in err
    assert {p.name: p.read_bytes() for p in (tmp_path / "out").iterdir()} == before
    assert not (tmp_path / "new").exists()
    assert not list(tmp_path.glob("**/*.partial"))


# --- the table: is the snapshot a final state? -------------------------------------------------
# setup(tmp) -> snapshot path; warning phrase on stderr (None: none); input_state.final

STATE_CASES = {
    "last_good": (lambda t: snapshot(t, "last_good.h5", time=50.0), "last_good.h5", False),
    "unstable_summary": (lambda t: (summary(t, termination="unstable: density", t_end=50.0),
                                    snapshot(t, "final.h5", time=50.0))[1],
                         "termination = 'unstable: density'", False),
    "intermediate_snapshot": (lambda t: (summary(t, termination="settled: quiet", t_end=900.0),
                                         snapshot(t, "snapshot_0003.h5", time=300.0))[1],
                              "before the run's end t_end = 900 s", False),
    "settled_final": (lambda t: (summary(t, termination="settled: quiet", t_end=900.0),
                                 snapshot(t, "final.h5", time=900.0))[1], None, True),
    "no_summary": (lambda t: snapshot(t, "state.h5"), None, None),
}


@pytest.mark.parametrize("case", sorted(STATE_CASES))
def test_handoff_warns_when_the_input_is_not_a_final_state(tmp_path, capsys, caplog, case):
    setup, phrase, final = STATE_CASES[case]
    snap = setup(tmp_path)
    assert handoff_main([str(snap), "-o", str(tmp_path / "out"), "-q"]) == 0
    # the warning is logged (on stderr from the command line; pytest captures the log)
    err = capsys.readouterr().err + caplog.text
    state = json.loads((tmp_path / "out" / "handoff.json").read_text())["input_state"]
    assert state["final"] is final
    if phrase is None:
        assert "warning" not in err and state["warning"] is None, err
    else:
        assert phrase in err and "not the final state" in err
        assert phrase in state["warning"]


# --- the table: reaccumulate -------------------------------------------------------------------

def _truncate(path, keep=1000):
    data = path.read_bytes()
    path.write_bytes(data[:keep])


REACC_CASES = {
    "handoff_dir_missing": (lambda t: [t / "nothing", "-o", t / "r"], 2, "not a directory",
                            ["r"]),
    "handoff_bin_missing": (lambda t: (os.remove(handoff_dir(t) / "handoff.bin"),
                                       [t / "h", "-o", t / "r"])[1], 2,
                            "handoff.bin: missing", ["r"]),
    "handoff_bin_truncated": (lambda t: (_truncate(handoff_dir(t) / "handoff.bin"),
                                         [t / "h", "-o", t / "r"])[1], 2,
                              "handoff.bin: not a complete REBOUND simulation file", ["r"]),
    "handoff_json_broken": (lambda t: (_truncate(handoff_dir(t) / "handoff.json", 50),
                                       [t / "h", "-o", t / "r"])[1], 2,
                            "handoff.json: not valid JSON", ["r"]),
    "handoff_json_nan_mass": (lambda t: (edit_json(handoff_dir(t) / "handoff.json",
                                                   M_tot=float("nan")),
                                         [t / "h", "-o", t / "r"])[1], 2, "key M_tot = nan",
                              ["r"]),
    "bodies_count_differs": (lambda t: (_drop_bodies(handoff_dir(t)),
                                        [t / "h", "-o", t / "r"])[1], 2, "lists 55 bodies",
                             ["r"]),
    "nan_spin": (lambda t: (_nan_spin(handoff_dir(t)), [t / "h", "-o", t / "r"])[1], 2,
                 "bodies/spin of particle 2 (body '1002')", ["r"]),
    "nan_velocity_in_handoff_bin": (lambda t: (nan_velocity_in_handoff_bin(handoff_dir(t)),
                                               [t / "h", "-o", t / "r"])[1], 2,
                                    "velocity of particle 4 (body '1004')", ["r"]),
    "nan_option": (lambda t: [handoff_dir(t), "-o", t / "r", "--t-end", "nan"], 2,
                   "--t-end", ["r"]),
    "negative_option": (lambda t: [handoff_dir(t), "-o", t / "r", "--dt-factor", "-1"], 2,
                        "--dt-factor", ["r"]),
    "resume_without_state": (lambda t: (os.mkdir(t / "r"),
                                        [handoff_dir(t), "-o", t / "r", "--resume"])[1], 2,
                             "state.json: missing (nothing to resume", ["r/archive.bin"]),
}


def _drop_bodies(h):
    with h5py.File(h / "bodies.h5", "a") as f:
        names = f["bodies/name"][()]
        del f["bodies/name"]
        f["bodies"].create_dataset("name", data=names[:-1])


def _nan_spin(h):
    with h5py.File(h / "bodies.h5", "a") as f:
        spin = f["bodies/spin"][()]
        spin[2, 0] = np.nan
        f["bodies/spin"][...] = spin


@pytest.mark.parametrize("case", sorted(REACC_CASES))
def test_reaccumulate_bad_input(tmp_path, capsys, case):
    setup, status, phrase, absent = REACC_CASES[case]
    argv = [str(a) for a in setup(tmp_path)]
    capsys.readouterr()
    assert reaccumulate_main(argv + ["-q", "--no-progress"]) == status
    err = capsys.readouterr().err.strip()
    assert phrase in err and err.count("\n") == 0 and "Traceback" not in err, err
    assert "old Simulationarchives" not in err
    for rel in absent:
        assert not (tmp_path / rel).exists(), rel


def test_reaccumulate_numerical_trouble_exits_3_and_leaves_nothing(tmp_path, capsys,
                                                                   monkeypatch):
    import reaccumulation.run as run_mod
    h = handoff_dir(tmp_path)
    real_advance = run_mod._advance
    calls = []

    def poisoned(run, t0, t_stop_max):
        # one good chunk (archive.bin and state.* exist by then), then a NaN position
        calls.append(1)
        if len(calls) == 2:
            run.sim.particles[0].x = float("nan")
            run_mod._check_finite(run, *run_mod.particle_arrays(run.sim)[2:])
        return real_advance(run, t0, t_stop_max)
    monkeypatch.setattr(run_mod, "_advance", poisoned)
    assert reaccumulate_main([str(h), "-o", str(tmp_path / "r"), "-q", "--no-progress",
                              "--archive-interval", "1"]) == 3
    err = capsys.readouterr().err
    assert "numerical trouble" in err and "(handoff name '" in err, err
    assert not (tmp_path / "r").exists()
    # an existing output folder stays, emptied of the failed run's files
    (tmp_path / "r2").mkdir()
    (tmp_path / "r2" / "notes.txt").write_text("mine")
    calls.clear()
    assert reaccumulate_main([str(h), "-o", str(tmp_path / "r2"), "-q", "--no-progress"]) == 3
    assert sorted(p.name for p in (tmp_path / "r2").iterdir()) == ["notes.txt"]


# --- the table: the workflow's config (Snakemake dry runs) -------------------------------------

GOOD = {"target_types": ["hydro"], "radii": [10000.0], "resolutions": [300]}

WORKFLOW_CASES = {
    "speed_1e9": ("impact:\n  speed: 1.0e+9\n", 2, "config: impact.speed = 1000000000.0"),
    "unknown_sph_set_key": ("sph:\n  set:\n    stop.nonsense: 1\n", 2,
                            "config: sph.set.stop.nonsense: sph scene 'impact' rejects it"),
    "nan_radius": ("radii: [.nan]\n", 2, "config: radii[0] = nan: expected a finite number"),
    "inf_sph_set_value": ("sph:\n  set:\n    stop.t_end: .inf\n", 2,
                          "config: sph.set.stop.t_end = inf"),
    "bad_handoff_args": ("handoff:\n  args: --bogus\n", 2, "config: handoff.args = '--bogus'"),
    "nan_reaccumulate_args": ("reaccumulate:\n  args: --t-end nan\n", 2,
                              "config: reaccumulate.args = '--t-end nan'"),
    "unknown_material_parameter": (
        "target_types: [mine]\ncustom_target_types:\n  mine:\n    base: hydro\n"
        "    overrides: {bogus: 1}\n", 2, "config: custom_target_types.mine.overrides.bogus"),
    # YAML 1.2 numbers are numbers: the plan passes them on as such
    "yaml_1_2_numbers": ("impact:\n  speed: 3e3\nradii: [1e4]\nsph:\n  set:\n"
                         "    stop.max_wall_time_s: 2e2\n", 0,
                         "--set impact.speed=3000 --set impact.angle_deg=45"),
}


@pytest.mark.skipif(SNAKEMAKE is None, reason="snakemake is not installed")
@pytest.mark.parametrize("case", sorted(WORKFLOW_CASES))
def test_workflow_config_checked_at_the_dry_run(tmp_path, case):
    body, status, phrase = WORKFLOW_CASES[case]
    text = "".join(f"{k}: {json.dumps(v)}\n" for k, v in GOOD.items()
                   if not body.startswith(f"{k}:") and f"\n{k}:" not in body) + body
    cfg = tmp_path / "c.yaml"
    cfg.write_text(text)
    env = dict(os.environ, PATH=f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}")
    proc = subprocess.run([SNAKEMAKE, "-s", str(WORKFLOWS / "Snakefile"), "--directory",
                           str(tmp_path), "-n", "-p", "--cores", "1", "--configfile", str(cfg)],
                          cwd=tmp_path, capture_output=True, text=True, env=env, timeout=300)
    out = proc.stdout + proc.stderr
    assert proc.returncode == status, out
    assert phrase in out and "Traceback" not in out, out
    if status:
        assert out.strip().count("\n") == 0, out          # one line
    assert not (tmp_path / "runs").exists()


def test_yaml_1_2_numbers_replace_strings_but_keep_precedence(tmp_path):
    # Snakemake's config: file a.yaml (YAML 1.1: "2e-1" is a string), then b.yaml (a later
    # file) set span_dex to a different string; only values that are the same text as the
    # file's YAML 1.2 number become numbers
    (tmp_path / "a.yaml").write_text("energies: {span_dex: 2e-1, n: 3}\nradii: [1e4, 2.5e4]\n"
                                     "sph: {scene: '1e5'}\n")
    (tmp_path / "b.yaml").write_text("impact: {speed: 1.0e3}\n")
    config = {"energies": {"span_dex": "2e-1", "n": 3}, "radii": ["1e4", "2.5e4"],
              "sph": {"scene": "1e5"}, "impact": {"speed": "3e3"}}
    changed = config_checks.normalise_numbers(config, [tmp_path / "a.yaml",
                                                       tmp_path / "b.yaml"])
    assert config["energies"]["span_dex"] == 0.2 and config["radii"] == [1.0e4, 2.5e4]
    assert config["sph"]["scene"] == "1e5"          # quoted in the file: stays a string
    assert config["impact"]["speed"] == "3e3"       # not the file's text: left alone
    assert sorted(changed) == ["energies.span_dex", "radii[0]", "radii[1]"]
    with pytest.raises(config_checks.ConfigError, match=r"radii\[1\] = inf"):
        config_checks.check_finite({"radii": [1.0, float("inf")]})
