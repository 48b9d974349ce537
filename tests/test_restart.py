"""Restarts: a run killed after a checkpoint and resumed gives the uninterrupted end state.

Reference: bit-for-bit equality (REBOUND's simulation-archive standard; Spheral's restart
tests). The checkpoint holds every particle field, every registered work array (rates,
stress rates, the gravity field, the settling samples), the neighbour order of the spatial
re-sort, each process's own state (flaws, counters) and the scalars of the run loop. The
"kill" is the max_steps stop right after a checkpoint; the resume goes through the CLI
(``sph run --resume DIR --set stop.max_steps=N``).
"""
import os

import h5py
import numpy as np
import pytest

N_STEPS = 60
KILL_AT = 35      # the last checkpoint is at step 30: 5 steps are lost and redone
SETS = ["impact.n_target=300", "impact.projectile_radius=3000", "impact.angle_deg=30",
        "output.checkpoint_interval_steps=10", "output.diagnostics_interval_steps=5",
        "stop.settle.window=0.5", "stop.settle.t_min=0.5",
        "stop.settle.velocity_tolerance=1e-12"]   # monitor active, never settles


def _fields(path):
    with h5py.File(path, "r") as f:
        out = {name: d[()] for name, d in f["particles"].items()}
        out["time"] = f.attrs["time"]
    return out


def _scene_run(out, sets):
    from sph.run import run_scene
    from sph.scene import load_scene, scene_to_yaml
    scene = load_scene("impact", sets)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "scene.yaml"), "w") as f:
        f.write(scene_to_yaml(scene))
    return run_scene(scene, out)


@pytest.mark.parametrize("target_type, skin, substeps", [("friction", 0.0, 1),
                                                         ("friction_crushing_cohesion", 0.0, 1),
                                                         ("friction", 0.15, 1),
                                                         ("friction", 0.0, 4)])
def test_resume_is_bitwise(tmp_path, target_type, skin, substeps):
    # skin > 0: the neighbour lists are reused over steps; the checkpoint stores the input of
    # their last build and of the repairs since, so the resumed run sums the same neighbours
    # in the same order. substeps 4: gravity cycles of 4 steps (sph.gravity.process); the
    # checkpoint at step 30 lies inside the cycle of steps 29-32, so the open cycle (its
    # opening kick, elapsed time, steps left, the held field) must be restored exactly
    from sph.cli import main
    sets = SETS + [f"impact.target_type={target_type}", f"smoothing.neighbour_skin={skin}",
                   f"gravity.substeps={substeps}"]
    full = str(tmp_path / "full")
    killed = str(tmp_path / "killed")
    a = _scene_run(full, sets + [f"stop.max_steps={N_STEPS}"])
    b = _scene_run(killed, sets + [f"stop.max_steps={KILL_AT}"])
    assert b["termination"] == "max_steps" and b["steps"] == KILL_AT
    os.remove(os.path.join(killed, "final.h5"))      # as after a kill
    assert main(["run", "--resume", killed, "--set", f"stop.max_steps={N_STEPS}"]) == 0
    fa = _fields(os.path.join(full, "final.h5"))
    fb = _fields(os.path.join(killed, "final.h5"))
    assert a["steps"] == N_STEPS
    if skin > 0.0:
        # the fast projectile leaves its skin before contact: its lists are repaired, and
        # the checkpoint replays those repairs (sph.neighbours.NeighbourList)
        assert a["neighbour_repairs"] > 0
        # rows sized to their lists: between the bare entries (the mean candidates of a
        # reused list are >= the pairs inside the support) and the build's headroom
        from sph.neighbours import ROW_HEADROOM, ROW_SLACK
        per = a["neighbour_list_bytes_per_particle"] / 4.0
        assert a["mean_neighbours"] < per
        assert per < 2.0 * ROW_HEADROOM * a["mean_neighbours"] + ROW_SLACK + 1
    assert set(fa) == set(fb)
    for name in fa:
        assert np.array_equal(fa[name], fb[name]), name
    # the diagnostics continue the same log: the last rows agree exactly
    rows_a = open(os.path.join(full, "diagnostics.csv")).read().splitlines()
    rows_b = open(os.path.join(killed, "diagnostics.csv")).read().splitlines()
    assert rows_a[-1] == rows_b[-1]
