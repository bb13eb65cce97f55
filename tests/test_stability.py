"""The stiff and extreme suite (`sph-ros stability --quick`): every row does what it must.

The quick suite runs once for the module (about 2 minutes on 2 idle cores). A row must stay stable,
be caught by the named guard, or be refused at load; its checks (bounds justified in
sph_ros/stability/cases.py: water hammer U/c0, hydrostatic compression g H / c0^2, the issue's 1%
of sqrt(g H) for spurious speeds) must hold. Rows with a `known` failure are strict expected failures:
when the cause given there is fixed the test fails, so that the fix is seen and the mark removed.
"""
import json

import pytest

from sph_ros.stability import report
from sph_ros.stability.cases import EITHER, REFUSED, STABLE, cases
from sph_ros.stability.suite import outcome_as_expected, run_suite

CASES = [c for c in cases() if not c.full_only]


@pytest.fixture(scope="module")
def rows():
    return {r["name"]: r for r in run_suite(quick=True, workers=2)}


def _case_params():
    for c in CASES:
        marks = [pytest.mark.xfail(reason=f"known today: {c.known}", strict=True)] if c.known else []
        yield pytest.param(c.name, marks=marks, id=c.name)


@pytest.mark.slow
@pytest.mark.parametrize("name", list(_case_params()))
def test_row(rows, name):
    r = rows[name]
    assert outcome_as_expected(r), f"{name}: expected {r['expect']}, got {r['outcome']} ({r['message']})"
    if r["outcome"] == "refused":
        assert r["fields"] == ["time.dt"] and "stability limit" in r["message"]
    for c in r["checks"]:
        assert c["ok"], f"{name}: {c['key']} = {c['value']} not {c['op']} {c['bound']} ({c['why']})"


@pytest.mark.slow
def test_caught_rows_name_step_time_and_particle(rows):
    for r in rows.values():
        if r["outcome"] == "caught":
            assert r["step"] > 0 and r["t"] > 0 and r["particle"] >= 0
            assert f"step {r['step']}" in r["message"] and r["criterion"] in r["message"]


@pytest.mark.slow
def test_dt_sweep_brackets_the_limit(rows):
    """The load-time limit 0.4 h/c0 is where the guard starts catching: stable at and below it, caught above."""
    sweep = [c for c in CASES if c.group == "fixed dt sweep" and c.expect != REFUSED]
    assert any(c.dt_factor <= 1.0 for c in sweep) and any(c.dt_factor > 1.0 for c in sweep)
    for c in sweep:
        assert (rows[c.name]["outcome"] == "stable") == (c.dt_factor <= 1.0), c.name


@pytest.mark.slow
def test_table_written(rows, tmp_path):
    md = report.write(list(rows.values()), tmp_path, True, 1.0, "sph-ros stability --quick")
    text = md.read_text()
    for r in rows.values():
        assert f"| {r['name']} |" in text
    data = json.loads((tmp_path / "stability.json").read_text())
    assert len(data["rows"]) == len(CASES)


def test_every_group_of_the_issue_has_rows():
    groups = {c.group for c in CASES}
    assert {"stiff equation of state", "fixed dt sweep", "resolution", "violent impact", "extreme wavemaker",
            "long rest", "thin layers", "stabilisers", "scheme profiles"} <= groups
    assert all(c.expect in (STABLE, REFUSED, EITHER) or isinstance(c.expect, tuple) for c in cases())
