"""`sph-ros validate --quick` (what CI checks): every case runs under both profiles at three
resolutions, the report and plots are written, and the errors against the references stay within
tolerances taken from the references themselves (their scatter, or the physics a coarse weakly
compressible run cannot have), under both profiles unless a test says otherwise."""
import argparse
import json
import math

import pytest

from sph_ros.cli import main as cli_main
from sph_ros.scene.profiles import PROFILE_NAMES, PROFILES
from sph_ros.validation.cases import CASES
from sph_ros.validation.command import add_arguments

pytestmark = pytest.mark.slow
BOTH = pytest.mark.parametrize("profile", PROFILE_NAMES)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("validation")
    assert cli_main(["validate", "--quick", "--out", str(out)]) == 0  # 0: every run stable
    return out, json.loads((out / "results.json").read_text())


def finest(doc, case, profile):
    return [r for r in doc["cases"][case]["runs"] if r["profile"] == profile][-1]


def h_over_dx(profile):
    return PROFILES[profile][("resolution", "h_over_dx")]


def test_every_case_runs_at_three_resolutions_and_is_reported(report):
    out, doc = report
    md = (out / "report.md").read_text()
    assert set(doc["cases"]) == {c.name for c in CASES}
    for c in CASES:
        for prof in PROFILE_NAMES:
            runs = [r for r in doc["cases"][c.name]["runs"] if r["profile"] == prof]
            assert len(runs) >= 3 and [r["dx"] for r in runs] == sorted((r["dx"] for r in runs), reverse=True)
            for r in runs:
                assert r["status"] == "stable" and r["particles"] > 0 and r["wall_time_s"] > 0
                assert r["particle_steps_per_s"] > 0 and set(r["errors"]) == set(c.metrics)
            assert set(doc["cases"][c.name]["convergence_order"][prof]) == set(c.metrics)
        assert f"## {c.name}" in md
        assert (out / f"{c.name}_error_vs_time.png").stat().st_size > 0
        assert (out / f"{c.name}_against_reference.png").stat().st_size > 0
    assert (out / "error_vs_wall_time.png").stat().st_size > 0
    assert "## The cheapest configuration within 5, 10 and 20 %" in md


@BOTH
def test_hydrostatics(report, profile):
    # Exact answers; the run starts from the hydrostatic density but not from the equilibrium of the
    # discrete boundary, and sloshes: at dx = H/40 we allow 2 h/H (8 %) on the forces, which read the
    # water's pressure within a kernel of the face (under DBC a wall's corner share goes to the bed's
    # particles beside its foot), 2 % on the probes, and h/10 on the surface.
    _, doc = report
    r = finest(doc, "hydrostatic_2d", profile)
    h = h_over_dx(profile) * r["dx"]
    assert r["errors"]["wall_force"] < 2 * h / 0.5
    assert r["errors"]["box_force"] < 2 * h / 0.4
    assert r["errors"]["pressure_rms"] < 0.02
    assert r["errors"]["surface_m"] < 0.1 * h


@BOTH
def test_dam_break_front(report, profile):
    # The experiments disagree among themselves by up to 0.6 L in front position at equal T (Martin &
    # Moyce's small column runs behind their large one and behind Koshizuka & Oka), and all start with
    # a gate opening that the simulation does not have: we allow that spread, 0.6 L of RMS. Ritter's
    # 2 sqrt(g H0) is the frictionless limit and Martin & Moyce's fronts run 13 % below it: a bound of
    # 30 % keeps the SPH front between "well slower than the experiments" and inviscid theory.
    _, doc = report
    r = finest(doc, "dam_break_2d", profile)
    for series in ("koshizuka_oka_1996", "martin_moyce_1952_a2.25in", "martin_moyce_1952_a1.125in"):
        assert r["errors"][f"front_rms_{series}"] < 0.6
    assert r["errors"]["front_speed_vs_ritter"] < 0.3
    assert r["values"]["front_speed_dZdT"] < 2.0 * 1.05  # not faster than Ritter


@BOTH
def test_piston_waves_against_biesel(report, profile):
    # Linear theory is exact for this H/L = 0.03 wave; the coarse runs resolve its height by 1-2
    # particles and their viscosity only removes energy: the measured waves must be lower than Biesel's
    # (5 % allowed for the beach's partial reflection), and their mean shortfall under one half.
    _, doc = report
    r = finest(doc, "piston_wave_2d", profile)
    target = r["values"]["biesel_H_over_S"]
    assert target == pytest.approx(1.299, abs=1e-3)  # 2 (cosh 2kh - 1)/(sinh 2kh + 2kh), kh = 1.373
    for ratio in r["values"]["measured_H_over_S"].values():
        assert 0.0 < ratio < 1.05 * target
    assert r["errors"]["height_over_stroke"] < 0.5


@BOTH
def test_green_water_front_over_the_deck(report, profile):
    # The seed finds the front 4 % faster than the dam-break value 2 sqrt(g H0); the run must overtop
    # the deck, and at dx = 4 cm (6 particles over H0) we allow 50 %.
    _, doc = report
    r = finest(doc, "large_wave_deck_2d", profile)
    assert r["values"]["H0_m"] > 0.0
    assert math.isfinite(r["errors"]["front_speed_vs_2sqrt_gH0"])
    assert r["errors"]["front_speed_vs_2sqrt_gH0"] < 0.5


@BOTH
def test_yeh_petroff_force(report, profile):
    # The wrench topic's force (under DBC the momentum the water exchanges with the column's particles)
    # against the digitized force, which scatters by +-2 N about its 18 N plateau (11 %); the SPH force
    # rings at the acoustic period of c0 = 10 sqrt(g H). At dx = 3 cm (4 particles across the column) we
    # allow 40 % on the peak and the plateau.
    _, doc = report
    r = finest(doc, "yeh_petroff_dry_3d", profile)
    assert r["errors"]["peak_force"] < 0.4
    assert r["errors"]["plateau_force"] < 0.4


@BOTH
def test_yeh_petroff_velocity(report, profile):
    # The digitized velocity scatters by +-0.1 m/s (7 %); at dx = 3 cm we allow 30 % RMS.
    _, doc = report
    assert finest(doc, "yeh_petroff_dry_3d", profile)["errors"]["velocity_rms"] < 0.3


@pytest.mark.parametrize("profile", [
    pytest.param("seed", marks=pytest.mark.xfail(strict=True, reason=(
        "known today: under the seed's scheme the one-sided fluid average's peak reads 59 N against 33.1 N at "
        "dx = 3 cm (+79 %): the impact's acoustic transient in the water's own pressure"))),
    pytest.param("modern", marks=pytest.mark.xfail(strict=True, reason=(
        "known today: under the modern profile the one-sided fluid average's plateau reads 7.1 N against 17.9 N "
        "at dx = 3 cm (60 % low): next to a dynamic boundary the water stands back from the face and the boundary "
        "particles' own pressure carries most of the load, which this estimate does not read (the wrench "
        "topic's, the test above, does)")))])
def test_yeh_petroff_fluid_side_force(report, profile):
    # The records' second estimate, with the allowance of the wrench topic's above.
    _, doc = report
    r = finest(doc, "yeh_petroff_dry_3d", profile)
    assert r["errors"]["peak_force_fluid_side"] < 0.4
    assert r["errors"]["plateau_force_fluid_side"] < 0.4


@BOTH
def test_yeh_petroff_force_profile_at_the_peak(report, profile):
    # The bore that hits the column is shallower than the 0.3 m reservoir it came from (Ritter's depth
    # at the column is at most 4/9 of it): the load at the peak must sit on the column's lower part,
    # its centroid below 0.3 m and above the bed, and the profile must be plotted.
    out, doc = report
    v = finest(doc, "yeh_petroff_dry_3d", profile)["values"]
    assert 0.0 < v["peak_centroid_z_m"] < 0.3
    assert (out / "yeh_petroff_dry_3d_force_profile.png").stat().st_size > 0


def test_wall_pressure_plateau_and_noise(report):
    # Buchner's experiment (sph_ros/validation/data/buchner_2002_wall_pressure.csv): once the run-up has fallen
    # back, sensor P1 (0.16 m up the far wall) reads 0.54 rho0 g H. At the quick report's finest H/40 the surge
    # reaches the wall 0.03-0.09 m deep by Ritter's solution over T = t sqrt(g/H) = 2.5-4, i.e. 2-6 particles:
    # the water it brings is known to about one particle in four, so the plateau is held to 30 %. The acoustic
    # noise of the modern scheme must not dominate the signal (sd / mean <= 0.3, issue 14's bound). The
    # seed's scheme (no density diffusion) is known to be dominated by that noise (sd / mean 7-13 at the
    # quick resolutions): it is reported, not bounded.
    _, doc = report
    r = finest(doc, "wall_pressure_2d", "modern")
    assert r["values"]["plateau_P1_experiment"] == pytest.approx(0.54, abs=0.01)  # the window is the plateau
    assert r["errors"]["plateau_P1"] < 0.3
    assert r["errors"]["noise_P1"] < 0.3


@BOTH
def test_sloshing_period_energy_and_volume(report, profile):
    # Mass is exact, so the volume sum m/rho moves only with the density, by Mach^2 ~ 1 % at most;
    # nothing in the scheme may create energy: the total (kinetic + potential + internal) may rise only
    # by the integrators' O(dt^2) oscillation, 1e-4 of it in tests/test_integrators.py, so 1e-3 here
    # (the sloshing energy itself is 1/600 of the total, too small a scale: the start's settling of the
    # lattice moves a few % of it); linear theory gives the first mode's period. The runs slosh 5-10 %
    # faster than linear theory at every resolution run so far (docs/validation.md): 15 % bounds a
    # regression.
    _, doc = report
    r = finest(doc, "sloshing_2d", profile)
    assert r["values"]["period_linear_s"] == pytest.approx(1.18, abs=0.02)
    assert r["errors"]["volume_drift"] < 0.01
    assert r["values"]["energy_rise_over_initial_energy"] < 1e-3
    assert r["errors"]["period_vs_linear"] < 0.15


def test_an_unknown_case_is_refused(tmp_path, capsys):
    assert cli_main(["validate", "--quick", "--cases", "no_such_case", "--out", str(tmp_path)]) == 2
    assert "no_such_case" in capsys.readouterr().err


def test_repeated_flags_add_up():
    # `--set a=1 --set b=2` must keep both overrides (as `sph-ros run --set` does): with the last one alone,
    # an mDBC comparison given a second override ran without its first
    p = argparse.ArgumentParser()
    add_arguments(p)
    a = p.parse_args(["--set", "physics.alpha=0.02", "--set", "boundary.method=mdbc", "time.cfl=0.2",
                      "--profiles", "seed", "--profiles", "modern", "--cases", "hydrostatic_2d"])
    assert a.overrides == ["physics.alpha=0.02", "boundary.method=mdbc", "time.cfl=0.2"]
    assert a.profiles == ["seed", "modern"] and a.cases == ["hydrostatic_2d"]
    assert p.parse_args([]).profiles is None  # None: every profile
