"""The Snakemake workflow: dry runs of the shipped configs and profiles, config validation,
the aggregate + plot scripts on synthetic run directories, a full (real, not dry) Snakemake
run with stand-in stage CLIs that produce LS2012-law outcomes from a known Q*_RD, and an
end-to-end run with the real stages once they are installed.

Stand-in truth: M_lr/M_tot from the Leinhardt & Stewart (2012) universal law for a chosen
Q*_RD (reaccumulation.scaling_laws.largest_remnant_fraction); the energy-balance measure is
the same fraction times 1.05 (capped at 1).
"""
import csv
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import yaml

from reaccumulation import qstar
from reaccumulation import scaling_laws as sl

REPO = Path(__file__).resolve().parents[1]
WORKFLOWS = REPO / "workflows"
SNAKEFILE = WORKFLOWS / "Snakefile"
BIN = Path(sys.executable).parent
SNAKEMAKE = shutil.which("snakemake", path=str(BIN)) or shutil.which("snakemake")

pytestmark = pytest.mark.skipif(SNAKEMAKE is None, reason="snakemake is not installed")

#: truth of the stand-in stages: Q*_RD = factor x the LS2012 self-consistent value
TRUE_FACTOR = {"hydro": 1.3, "friction": 6.5}


def snakemake(tmp_path, *args, env=None, check=True):
    cmd = [SNAKEMAKE, "-s", str(SNAKEFILE), "--directory", str(tmp_path), *args]
    run_env = dict(os.environ)
    run_env["PATH"] = f"{BIN}{os.pathsep}{run_env.get('PATH', '')}"
    run_env.update(env or {})
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, env=run_env, timeout=600)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


def write_config(tmp_path, **cfg):
    path = tmp_path / "test_config.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return str(path)


# --- dry runs --------------------------------------------------------------------------------

def test_default_config_dry_run(tmp_path):
    out = snakemake(tmp_path, "-n", "--cores", "1").stdout
    counts = dict(re.findall(r"^(\w+)\s+(\d+)$", out, flags=re.M))
    # 2 types x 1 radius x 4 energies x 2 resolutions, three stages each, one aggregation
    assert counts["sph"] == counts["handoff"] == counts["reaccumulate"] == "16"
    assert counts["qstar"] == counts["plot_qstar"] == "1" and "qstar_pass1" not in counts


def test_full_config_dry_run(tmp_path):
    proc = snakemake(tmp_path, "-n", "--cores", "1", "--configfile", str(WORKFLOWS / "config" / "full.yaml"))
    assert "qstar_pass1" in proc.stdout      # the refinement checkpoint is part of the DAG
    for name in ("hydro", "friction_crushing_cohesion", "basalt_intact"):
        assert f"runs/{name}/Rt100000/N500000/" in proc.stdout


@pytest.mark.parametrize("name, first_pass", [("paper_lowres", 38), ("paper_lowres_n2000", 29),
                                              ("paper_basalt_lowres", 15),
                                              # 4 types x 3 radii x 2 resolutions x 5 energies
                                              ("paper_fig5", 120),
                                              # 3 types x 2 radii x 2 resolutions x 5
                                              ("paper_fig5_1e4", 60),
                                              # 2 types x 2 radii x 2 resolutions x 5
                                              ("paper_fig5_1e4_switch", 40)])
def test_paper_comparison_configs_dry_run(tmp_path, name, first_pass):
    """The configs of benchmarks/paper/ validate and plan their first pass plus refinement."""
    proc = snakemake(tmp_path, "-n", "--cores", "1", "--configfile",
                     str(WORKFLOWS / "config" / f"{name}.yaml"))
    counts = dict(re.findall(r"^(\w+)\s+(\d+)$", proc.stdout, flags=re.M))
    assert counts["sph"] == str(first_pass) and "qstar_pass1" in counts


def test_switch_config_passes_the_viscosity_switch_to_every_sph_run(tmp_path):
    """paper_fig5_1e4_switch.yaml differs from paper_fig5_1e4.yaml by the switch only: each
    of its SPH commands carries it (and the energies of the first pass are the same)."""
    def sph_commands(name):
        (tmp_path / name).mkdir()
        proc = snakemake(tmp_path / name, "-n", "-p", "--cores", "1", "--configfile",
                         str(WORKFLOWS / "config" / f"{name}.yaml"),
                         "--config", "target_types=[hydro]")
        return re.findall(r"sph run impact [^>]*", proc.stdout + proc.stderr)
    switch, constant = sph_commands("paper_fig5_1e4_switch"), sph_commands("paper_fig5_1e4")
    assert len(switch) == len(constant) == 20
    assert all("--set artificial_viscosity.switch=morris_monaghan" in c for c in switch)
    assert not any("artificial_viscosity" in c for c in constant)
    q_r = lambda cmds: sorted(re.search(r"impact.Q_R=(\S+)", c).group(1) for c in cmds)
    assert q_r(switch) == q_r(constant)


def test_slurm_profile_dry_run(tmp_path):
    proc = snakemake(tmp_path, "-n", "--profile", str(WORKFLOWS / "profiles" / "slurm"),
                     "--configfile", str(WORKFLOWS / "config" / "full.yaml"))
    assert "slurm_partition=" in proc.stdout and "runtime=4320" in proc.stdout


def test_local_profile_dry_run(tmp_path):
    proc = snakemake(tmp_path, "-n", "--profile", str(WORKFLOWS / "profiles" / "local"))
    assert "rule sph" in proc.stdout


def test_stage_command_line_contract(tmp_path):
    cfg = write_config(
        tmp_path, target_types=["rubble_mu06"], radii=[5000.0], resolutions=[400],
        energies={"n": 1}, impact={"speed": 4000.0, "angle_deg": 30.0},
        custom_target_types={"rubble_mu06": {"base": "friction", "library": "basalt",
                                             "overrides": {"damaged_friction_mu_d": 0.6}}},
        first_guess={"rubble_mu06": {"law": "fixed", "Q_R": 1234.0}},
        sph={"set": {"stop.t_end": 100.0}}, handoff={"args": "--min-fragment-particles 2"})
    out = snakemake(tmp_path, "-n", "-p", "--cores", "1", "--configfile", cfg).stdout
    run = "runs/rubble_mu06/Rt5000/N400/QR1234"
    assert (f"sph run impact -o {run}/sph --set impact.target_radius=5000 --set impact.Q_R=1234 "
            "--set impact.speed=4000 --set impact.angle_deg=30 --set impact.target_type=friction "
            "--set impact.n_target=400 --set materials.target.library=basalt "
            "--set materials.target.overrides.damaged_friction_mu_d=0.6 --set stop.t_end=100.0") in out
    assert f"handoff {run}/sph/final.h5 -o {run}/handoff --min-fragment-particles 2" in out
    assert f"reaccumulate {run}/handoff -o {run}/reacc" in out


# --- config validation -----------------------------------------------------------------------

@pytest.mark.parametrize("cfg,expect", [
    (dict(target_types=["hydro"], radii=[-1000.0], resolutions=[300]),
     ["radii", "-1000.0", "minimum"]),
    (dict(target_types=["hydro", "rubble"], radii=[1000.0], resolutions=[300]),
     ["target_types[1]", "rubble", "unknown target type"]),
    (dict(target_types=["hydro"], radii=[1000.0], resolutions=[0]),
     ["resolutions", "minimum"]),
    (dict(target_types=["hydro"], radii=[1000.0], resolutions=[300], impact={"angle_deg": 95}),
     ["angle_deg", "95"]),
    (dict(target_types=["hydro"], radii=[1000.0], resolutions=[300], radius=[1.0]),
     ["radius", "Additional properties"]),
    (dict(target_types=["mine"], radii=[1000.0], resolutions=[300],
          custom_target_types={"mine": {"base": "granular"}}),
     ["base", "granular"]),
])
def test_schema_rejects_bad_config(tmp_path, cfg, expect):
    proc = snakemake(tmp_path, "-n", "--cores", "1", "--configfile", write_config(tmp_path, **cfg),
                     check=False)
    assert proc.returncode != 0
    text = proc.stdout + proc.stderr
    for piece in expect:
        assert piece in text, text


# --- aggregate + plot on synthetic run directories ---------------------------------------------

def fake_run(run_dir, target_type, R_t, Q_R, n_target, q_true, rho=1300.0, v=3000.0, angle=45.0,
             eb_factor=1.05):
    """A run directory as the three stages (and the workflow's point.json) would leave it."""
    run_dir = Path(run_dir)
    M_t = float(sl.sphere_mass(R_t, rho))
    m_p = float(sl.mass_ratio_for_energy(Q_R, v)) * M_t
    M_tot = M_t + m_p
    f = float(sl.largest_remnant_fraction(Q_R, q_true))
    f_eb = min(1.0, f * eb_factor)
    for sub in ("sph", "handoff", "reacc"):
        (run_dir / sub).mkdir(parents=True, exist_ok=True)
    (run_dir / "point.json").write_text(json.dumps(dict(
        units="SI", target_type=target_type, base_type=target_type, library=None, overrides={},
        density=rho, R_t=R_t, Q_R_requested=Q_R, n_target=n_target, speed=v, angle_deg=angle)))
    (run_dir / "sph" / "summary.json").write_text(json.dumps(dict(
        n_particles=int(n_target * 1.01), dim=3, steps=1000, t_end=500.0, wall_time_s=12.5,
        termination="settled", energy_error=1e-3, momentum_error=1e-6,
        Q=float(sl.specific_impact_energy(m_p, M_t, v)), Q_R=Q_R,
        R_C1=float(sl.combined_radius(M_tot)),
        impact=dict(R_t=R_t, R_p=float(sl.sphere_radius(m_p, rho)), M_t=M_t, m_p=m_p))))
    (run_dir / "handoff" / "handoff.json").write_text(json.dumps(dict(
        M_tot=M_tot, n_bodies=int(n_target * 1.01), n_dropped=0,
        energy_balance=dict(M_lr=f_eb * M_tot, M_lr_over_M_tot=f_eb, M_second=0.01 * M_tot,
                            iterations=5))))
    (run_dir / "reacc" / "remnant.json").write_text(json.dumps(dict(
        M_lr=f * M_tot, M_lr_over_M_tot=f, M_second=0.01 * M_tot, n_bodies=50,
        energy_balance_M_lr=f_eb * M_tot, relative_difference=(f - f_eb) / f_eb,
        t_end=86400.0, wall_time_s=3.0)))
    return run_dir


def test_aggregate_and_plot_scripts_recover_synthetic_truth(tmp_path):
    truth = {("hydro", 3000.0): 300.0, ("hydro", 30000.0): 9000.0,
             ("friction", 3000.0): 2000.0, ("friction", 30000.0): 40000.0}
    dirs = []
    for (target_type, R_t), q_true in truth.items():
        for n_target, shift in ((300, 1.0), (1000, 1.1)):          # resolution error 0.041 dex
            for k in range(-3, 4):
                Q_R = q_true * shift * 10 ** (0.15 * k + 0.05)
                dirs.append(fake_run(tmp_path / f"runs/{target_type}/{R_t:g}/{n_target}/{k}",
                                     target_type, R_t, Q_R, n_target, q_true * shift))
    # one radius never bracketed: every remnant larger than half the mass
    for k in range(3):
        dirs.append(fake_run(tmp_path / f"runs/friction/100/300/{k}", "friction", 100.0,
                             10.0 * 2 ** k, 300, 1.0e3))
    out = tmp_path / "results"
    subprocess.run([sys.executable, str(WORKFLOWS / "scripts" / "aggregate.py"),
                    "--qstar", str(out / "qstar.json"), "--table", str(out / "runs.tsv"),
                    *map(str, dirs)], check=True, capture_output=True, text=True)
    subprocess.run([sys.executable, str(WORKFLOWS / "scripts" / "plot_qstar.py"), str(out / "qstar.json"),
                    "--qstar-png", str(out / "q.png"), "--mlr-png", str(out / "m.png")],
                   check=True, capture_output=True, text=True)
    doc = json.loads((out / "qstar.json").read_text())
    assert doc["units"] == "SI"
    for (target_type, R_t), q_true in truth.items():
        entry = next(e for e in doc[target_type] if e["R_t"] == R_t)
        q_finest = q_true * 1.1              # the nominal value is the finest resolution's
        assert entry["bracketed"] and entry["resolution"] == 1000
        assert abs(math.log10(entry["Q_RD_star"] / q_finest)) < 0.02
        budget = entry["error_budget"]
        assert budget["resolution_dex"] == pytest.approx(math.log10(1.1), abs=0.02)
        assert budget["estimator_dex"] == pytest.approx(0.075)      # half of 0.15 dex
        assert entry["Q_RD_star_err_dex"] == pytest.approx(math.hypot(0.075, budget["resolution_dex"]))
        assert entry["Q_RD_star_err"] > 0 and entry["R_C1"] > R_t
        assert entry["energy_balance"]["Q_RD_star"] > entry["Q_RD_star"]
        assert len(entry["runs"]) == 14
    small = next(e for e in doc["friction"] if e["R_t"] == 100.0)
    assert small["bracketed"] is False and small["limit"] == "lower" and small["Q_RD_star"] is None
    assert small["next_energies"]["reason"] == "extend_up"
    fit = doc["fit"]["hydro"]
    assert fit["terms"] == "gravity" and fit["n_points"] == 2   # two bracketed radii
    rows = (out / "runs.tsv").read_text().splitlines()
    assert rows[0].split("\t")[:3] == ["target_type", "R_t", "n_target"] and len(rows) == 1 + len(dirs)
    assert "settled" in rows[1]
    for png in ("q.png", "m.png"):
        assert (out / png).stat().st_size > 10_000


def test_aggregate_carries_ensemble_scatter_and_cross_check(tmp_path):
    # one series of 7 runs (hydro, 3 km, 300 particles) whose N-body stage ran as an ensemble
    # of 3 with std 0.02 and ended with nothing bound and unmerged: the scatter term is the
    # propagated std of the bracketing pair (qstar.scatter_dex, checked against its hand
    # arithmetic in test_qstar.py), the verdict per run is |f - f_eb| > 2 x 0.02
    q_true, dirs = 300.0, []
    for k in range(-3, 4):
        d = fake_run(tmp_path / f"runs/{k}", "hydro", 3000.0, q_true * 10 ** (0.15 * k + 0.05),
                     300, q_true)
        path = d / "reacc" / "remnant.json"
        rep = json.loads(path.read_text())
        f = rep["M_lr_over_M_tot"]
        rep["M_lr_bound_over_M_tot"] = f
        rep["ensemble"] = {"K": 3, "M_lr_over_M_tot_mean": f, "M_lr_over_M_tot_std": 0.02,
                           "M_lr_bound_over_M_tot_mean": f}
        path.write_text(json.dumps(rep))
        dirs.append(d)
    out = tmp_path / "results"
    subprocess.run([sys.executable, str(WORKFLOWS / "scripts" / "aggregate.py"),
                    "--qstar", str(out / "qstar.json"), "--table", str(out / "runs.tsv"),
                    *map(str, dirs)], check=True, capture_output=True, text=True)
    subprocess.run([sys.executable, str(WORKFLOWS / "scripts" / "plot_qstar.py"),
                    str(out / "qstar.json"), "--qstar-png", str(out / "q.png"),
                    "--mlr-png", str(out / "m.png"), "--cross-check-png", str(out / "c.png")],
                   check=True, capture_output=True, text=True)
    entry = json.loads((out / "qstar.json").read_text())["hydro"][0]
    runs = sorted(entry["runs"], key=lambda r: r["Q_R"])
    expect = qstar.scatter_dex([r["Q_R"] for r in runs], [r["M_lr_over_M_tot"] for r in runs],
                               [0.02] * len(runs))
    assert expect > 0
    assert entry["error_budget"]["scatter_dex"] == pytest.approx(expect, rel=1e-9)
    assert entry["Q_RD_star_err_dex"] == pytest.approx(
        math.hypot(entry["error_budget"]["estimator_dex"], expect), rel=1e-9)
    table = list(csv.DictReader(io.StringIO((out / "runs.tsv").read_text()), delimiter="\t"))
    n_disagree = 0
    for row in table:
        f, f_eb = float(row["M_lr_over_M_tot"]), float(row["M_lr_over_M_tot_energy_balance"])
        if max(f, f_eb) < qstar.CROSS_CHECK_MIN_FRACTION:
            assert row["cross_check"] == "below_range"
            continue
        verdict = "disagree" if abs(f - f_eb) > 2 * 0.02 else "agree"
        assert row["cross_check"] == verdict
        assert float(row["cross_check_sigma"]) == pytest.approx(0.02, rel=1e-12)
        assert row["ensemble_K"] == "3"
        n_disagree += verdict == "disagree"
    n_verdict = sum(row["cross_check"] in ("agree", "disagree") for row in table)
    assert 0 < n_disagree < n_verdict < len(table)     # every branch is exercised
    assert entry["cross_check"]["n_disagree"] == n_disagree
    assert (out / "c.png").stat().st_size > 10_000


# --- a real Snakemake run with stand-in stages ----------------------------------------------

FAKE_STAGE = textwrap.dedent('''\
    #!{python}
    """Stand-in for the {name} stage CLI (tests only): LS2012-law outcomes from a known Q*_RD."""
    import json, os, sys
    sys.path.insert(0, {repo!r})
    from reaccumulation import scaling_laws as sl
    TRUE_FACTOR = {factors!r}
    args = sys.argv[1:]
    out = args[args.index("-o") + 1]
    os.makedirs(out, exist_ok=True)
    name = {name!r}
    if name == "sph":
        sets = dict(a.split("=", 1) for a in args[args.index(args[0]) + 1:] if "=" in a)
        R_t, Q_R = float(sets["impact.target_radius"]), float(sets["impact.Q_R"])
        v, angle, kind = float(sets["impact.speed"]), float(sets["impact.angle_deg"]), sets["impact.target_type"]
        M_t = float(sl.sphere_mass(R_t, 1300.0)); m_p = float(sl.mass_ratio_for_energy(Q_R, v)) * M_t
        q_true = TRUE_FACTOR[kind] * sl.ls2012_qstar_for_target(R_t, 1300.0, 1300.0, v, angle)
        state = dict(M_tot=M_t + m_p, f=float(sl.largest_remnant_fraction(Q_R, q_true)))
        open(os.path.join(out, "final.h5"), "w").write(json.dumps(state))
        json.dump(dict(n_particles=int(sets["impact.n_target"]) + 20, dim=3, steps=10, t_end=1.0,
                       wall_time_s=0.01, termination="settled", energy_error=0.0, momentum_error=0.0,
                       Q=float(sl.specific_impact_energy(m_p, M_t, v)), Q_R=Q_R,
                       R_C1=float(sl.combined_radius(M_t + m_p)),
                       impact=dict(R_t=R_t, R_p=float(sl.sphere_radius(m_p, 1300.0)), M_t=M_t, m_p=m_p)),
                  open(os.path.join(out, "summary.json"), "w"))
    elif name == "handoff":
        state = json.load(open(args[0]))
        f_eb = min(1.0, 1.05 * state["f"])
        json.dump(dict(M_tot=state["M_tot"], n_bodies=100, n_dropped=0, state=state,
                       energy_balance=dict(M_lr=f_eb * state["M_tot"], M_lr_over_M_tot=f_eb,
                                           M_second=0.0, iterations=3)),
                  open(os.path.join(out, "handoff.json"), "w"))
    else:
        h = json.load(open(os.path.join(args[0], "handoff.json")))
        f, M = h["state"]["f"], h["M_tot"]
        json.dump(dict(M_lr=f * M, M_lr_over_M_tot=f, M_second=0.0, n_bodies=10,
                       energy_balance_M_lr=h["energy_balance"]["M_lr"],
                       relative_difference=f / h["energy_balance"]["M_lr_over_M_tot"] - 1.0,
                       t_end=3600.0, wall_time_s=0.01, M_tot=M, setup=dict(rho_bulk=1300.0),
                       removed=dict(n_escaped=0, mass_escaped=0.0, n_lost_box=0, mass_lost_box=0.0)),
                  open(os.path.join(out, "remnant.json"), "w"))
        import h5py  # the end state `sfd` reads: the remnant and nine equal bodies
        with h5py.File(os.path.join(out, "remnant_bodies.h5"), "w") as b:
            b["bodies/mass"] = [f * M] + [(1.0 - f) * M / 9] * 9
            b["bodies/body_id"] = list(range(1, 11))
            for key in ("mergers/survivor", "mergers/absorbed"):
                b.create_dataset(key, shape=(0,), dtype="i8")
            b["handoff_names"] = [str(k).encode() for k in range(10)]
''')


@pytest.fixture
def fake_stages(tmp_path):
    bin_dir = tmp_path / "fake_bin"
    bin_dir.mkdir()
    for name in ("sph", "handoff", "reaccumulate"):
        script = bin_dir / name
        script.write_text(FAKE_STAGE.format(python=sys.executable, name=name, repo=str(REPO),
                                            factors=TRUE_FACTOR))
        script.chmod(0o755)
    return {"PATH": f"{bin_dir}{os.pathsep}{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}


def test_workflow_runs_end_to_end_with_stand_in_stages(tmp_path, fake_stages):
    cfg = write_config(tmp_path, target_types=["hydro", "friction"], radii=[10000.0],
                       resolutions=[300], energies={"n": 4, "span_dex": 1.5},
                       refine={"enabled": True, "n_new": 2})
    snakemake(tmp_path, "--cores", "2", "--configfile", cfg, env=fake_stages)
    doc = json.loads((tmp_path / "results" / "qstar.json").read_text())
    for target_type, factor in TRUE_FACTOR.items():
        entry = doc[target_type][0]
        q_true = factor * sl.ls2012_qstar_for_target(1.0e4, 1300.0, 1300.0, 3000.0, 45.0)
        assert entry["bracketed"]
        assert len(entry["runs"]) == 6                       # 4 first-pass + 2 refined energies
        # the refined bracket is a third of the 0.5 dex first-pass spacing
        assert entry["Q_RD_star_err_dex"] == pytest.approx(0.5 / 3 / 2, rel=0.02)
        assert abs(math.log10(entry["Q_RD_star"] / q_true)) < entry["Q_RD_star_err_dex"]
    for png in ("qstar_vs_RC1.png", "mlr_vs_QR.png", "sfd_hydro.png", "sfd_friction.png"):
        assert (tmp_path / "results" / png).exists()
    assert (tmp_path / "results" / "runs.tsv").read_text().count("\n") == 1 + 12
    # resumability: nothing to do on a second invocation ...
    again = snakemake(tmp_path, "-n", "--cores", "1", "--configfile", cfg, env=fake_stages)
    assert "Nothing to be done" in again.stdout + again.stderr
    # ... and a changed analysis setting reruns only the aggregation and the plots (params trigger)
    cfg2 = write_config(tmp_path, target_types=["hydro", "friction"], radii=[10000.0],
                        resolutions=[300], energies={"n": 4, "span_dex": 1.5},
                        refine={"enabled": True, "n_new": 2}, analysis={"method": "ls2012"})
    dry = snakemake(tmp_path, "-n", "--cores", "1", "--configfile", cfg2, env=fake_stages).stdout
    assert "rule qstar:" in dry and "rule sph:" not in dry and "rule reaccumulate:" not in dry
    # the HTML report with the figures and the run table
    snakemake(tmp_path, "--report", "report.html", "--configfile", cfg, env=fake_stages)
    assert (tmp_path / "report.html").stat().st_size > 10_000


# --- stand-in SPH, real handoff and reaccumulate --------------------------------------------

FAKE_SPH_SNAPSHOT = textwrap.dedent('''\
    #!{python}
    """Stand-in for `sph run` (tests only): a synthetic debris field in the snapshot schema
    whose bound mass fraction follows the LS2012 law for a known Q*_RD."""
    import json, os, sys
    sys.path.insert(0, {repo!r})
    import numpy as np
    from handoff.synthetic import debris_field, write_snapshot
    from reaccumulation import scaling_laws as sl
    args = sys.argv[1:]
    out = args[args.index("-o") + 1]
    os.makedirs(out, exist_ok=True)
    sets = dict(a.split("=", 1) for a in args if "=" in a)
    R_t, Q_R, v = float(sets["impact.target_radius"]), float(sets["impact.Q_R"]), float(sets["impact.speed"])
    q_true = {q_true!r}
    f = float(sl.largest_remnant_fraction(Q_R, q_true))
    n_core = int(sets["impact.n_target"])
    probe = debris_field(n_core, np.random.default_rng(0), core_radius=R_t, density=1300.0,
                         n_ejecta=0, n_fallback=0)
    n_bound = probe["n_core"]
    # ejecta fast enough to escape the whole mass, M_tot = M_core / f, not just the core
    d = debris_field(n_core, np.random.default_rng(1), core_radius=R_t, density=1300.0,
                     n_fallback=0, n_ejecta=int(round(n_bound * (1.0 / f - 1.0))),
                     ejecta_speed_factor=3.0 / f ** 0.5)
    write_snapshot(os.path.join(out, "final.h5"), d["position"], d["velocity"], d["mass"],
                   d["density"], smoothing_length=np.full(d["mass"].size, 1.3 * d["spacing"]))
    M_t = float(sl.sphere_mass(R_t, 1300.0)); m_p = float(sl.mass_ratio_for_energy(Q_R, v)) * M_t
    json.dump(dict(n_particles=int(d["mass"].size), dim=3, steps=1, t_end=0.0, wall_time_s=0.0,
                   termination="t_end", energy_error=0.0, momentum_error=0.0,
                   Q=float(sl.specific_impact_energy(m_p, M_t, v)), Q_R=Q_R,
                   R_C1=float(sl.combined_radius(M_t + m_p)),
                   impact=dict(R_t=R_t, R_p=float(sl.sphere_radius(m_p, 1300.0)), M_t=M_t, m_p=m_p)),
              open(os.path.join(out, "summary.json"), "w"))
''')

REAL_HANDOFF = all(shutil.which(s, path=f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}")
                   for s in ("handoff", "reaccumulate"))


@pytest.mark.skipif(not REAL_HANDOFF, reason="the handoff and reaccumulate CLIs are not installed")
def test_workflow_with_real_handoff_and_reaccumulate(tmp_path):
    """Synthetic SPH end states through the real `handoff` and `reaccumulate` stages."""
    q_true = 3000.0
    bin_dir = tmp_path / "fake_bin"
    bin_dir.mkdir()
    (bin_dir / "sph").write_text(FAKE_SPH_SNAPSHOT.format(python=sys.executable, repo=str(REPO),
                                                          q_true=q_true))
    (bin_dir / "sph").chmod(0o755)
    env = {"PATH": f"{bin_dir}{os.pathsep}{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}
    cfg = write_config(tmp_path, target_types=["hydro"], radii=[10000.0], resolutions=[200],
                       # Q_R = (0.40, 0.64, 1.01, 1.60) Q*: M_lr/M_tot from 0.8 down to 0.2
                       energies={"n": 4, "span_dex": 0.6},
                       first_guess={"hydro": {"law": "fixed", "Q_R": 0.8 * q_true}},
                       reaccumulate={"args": "--no-progress"})
    snakemake(tmp_path, "--cores", "2", "--configfile", cfg, env=env)
    doc = json.loads((tmp_path / "results" / "qstar.json").read_text())
    entry = doc["hydro"][0]
    assert entry["bracketed"] and len(entry["runs"]) == 4
    for run in entry["runs"]:
        truth = float(sl.largest_remnant_fraction(run["Q_R"], q_true))
        # the N-body remnant of a synthetic field: within 0.05 of its bound fraction
        assert run["M_lr_over_M_tot"] == pytest.approx(truth, abs=0.05)
        assert run["M_lr_over_M_tot_energy_balance"] == pytest.approx(truth, abs=0.05)
    # half-bracket (0.1 dex) plus the 0.05 remnant scatter through the law (~0.04 dex)
    assert abs(math.log10(entry["Q_RD_star"] / q_true)) < entry["Q_RD_star_err_dex"] + 0.04
    assert entry["energy_balance"]["bracketed"]


# --- the real stages, once they exist ---------------------------------------------------------

STAGES = ("sph", "handoff", "reaccumulate")


def real_stages_ready():
    """The three stage CLIs are installed and sph knows the built-in `impact` scene."""
    path = f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"
    if any(shutil.which(s, path=path) is None for s in STAGES):
        return False
    try:
        scenes = subprocess.run([shutil.which("sph", path=path), "scenes"], capture_output=True,
                                text=True, timeout=120).stdout
    except (OSError, subprocess.SubprocessError):
        return False
    return any(line.split()[:1] == ["impact"] for line in scenes.splitlines())


@pytest.mark.skipif(not real_stages_ready(),
                    reason="the stage CLIs (sph with its `impact` scene, handoff, reaccumulate) "
                           "are not all available yet")
def test_tiny_grid_end_to_end_with_real_stages(tmp_path):
    """A handful of very-low-resolution collisions through the real stages (minutes)."""
    cfg = write_config(tmp_path, target_types=["hydro"], radii=[10000.0], resolutions=[300],
                       energies={"n": 3, "span_dex": 1.5},
                       sph={"set": {"stop.max_wall_time_s": 60}},
                       reaccumulate={"args": "--no-progress"})
    snakemake(tmp_path, "--cores", "2", "--configfile", cfg)
    doc = json.loads((tmp_path / "results" / "qstar.json").read_text())
    entry = doc["hydro"][0]
    assert len(entry["runs"]) == 3
    for run in entry["runs"]:
        assert 0.0 <= run["M_lr_over_M_tot"] <= 1.0 + 1e-9
        assert run["n_particles"] >= 300 and run["termination"]
    assert entry["bracketed"] or entry["limit"] in ("lower", "upper")
    assert (tmp_path / "results" / "qstar_vs_RC1.png").exists()
