"""Malformed scenes and overrides: each is refused before anything is written, with an error that
names the field and says what is allowed."""
import copy

import pytest
import yaml

from sph_ros.run import run
from sph_ros.scene import SceneError, load_scene

BASE = {
    "name": "bad_input_base",
    "dimensions": 2,
    "resolution": {"dx": 0.02},
    "time": {"t_end": 0.1},
    "tank": {"min": [0.0, 0.0], "max": [1.0, 0.6]},
    "fluid": [{"min": [0.0, 0.0], "max": [0.3, 0.3]}],
    "wavemakers": [],
    "measurements": {"gauges": [{"name": "g1", "x": 0.5}]},
    "output": {"mcap": False, "rerun": False},
}


def _set(path, value):
    """Doc edit: set (or, with value DELETE, remove) the field at a path of keys and indices."""
    def edit(doc):
        node = doc
        for k in path[:-1]:
            node = node[k]
        if value is DELETE:
            del node[path[-1]]
        else:
            node[path[-1]] = value
        return doc
    return edit


DELETE = object()
PISTON = {"name": "paddle", "x": 0.05, "limits": {"stroke": 0.2}}
SINE = {"kind": "sine", "stroke": 0.3, "period": 1.0, "ramp": 0.0}

# (id, doc edit or override strings, field named in the error, text that says what is allowed)
CASES = [
    ("missing name", _set(["name"], DELETE), "name", "missing required field (a string)"),
    ("unknown top-level field", _set(["viscosity"], 0.1), "viscosity", "unknown field (allowed: name,"),
    ("unknown nested field", ["physics.alpah=0.1"], "physics.alpah", "unknown field (allowed: rho0,"),
    ("dx of wrong type", ["resolution.dx=fine"], "resolution.dx", "expected a number in (0, 10]"),
    ("dx NaN", ["resolution.dx=.nan"], "resolution.dx", "expected a number in (0, 10]"),
    ("dx negative", ["resolution.dx=-0.01"], "resolution.dx", "expected a number in (0, 10]"),
    ("dx zero", ["resolution.dx=0"], "resolution.dx", "expected a number in (0, 10]"),
    ("h/dx too large", ["resolution.h_over_dx=5"], "resolution.h_over_dx", "expected a number in [0.5, 3]"),
    ("unknown kernel", ["resolution.kernel=wendland"], "resolution.kernel", "expected one of 'cubic_spline'"),
    ("dimensions 4", ["dimensions=4"], "dimensions", "expected one of 2, 3"),
    ("dt zero", ["time.dt=0"], "time.dt", "expected a number in (0, 10] or null"),
    ("dt above the stability limit", ["time.dt=0.01"], "time.dt", "exceeds the stability limit"),
    ("dt longer than t_end", ["time.dt=0.5", "time.allow_unstable_dt=true"], "time.dt", "longer than time.t_end"),
    ("t_end missing", _set(["time", "t_end"], DELETE), "time.t_end", "missing required field (a number in (0, 1e+06]"),
    ("cfl above 1", ["time.cfl=1.5"], "time.cfl", "expected a number in (0, 1]"),
    ("fluid outside the tank", ["fluid[0].max=[1.5, 0.3]"], "fluid[0]", "lies outside the tank"),
    ("no fluid", ["fluid=[]"], "fluid", "needs at least 1 entries"),
    ("fluid box inverted", ["fluid[0].max=[-0.1, 0.3]"], "fluid[0].max", "must exceed fluid[0].min"),
    ("3D point in a 2D scene", ["fluid[0].max=[0.3, 0.3, 0.3]"], "fluid[0].max", "expected a list of 2 numbers"),
    ("NaN coordinate", ["fluid[0].max=[0.3, .nan]"], "fluid[0].max[1]", "expected a finite number"),
    ("overlapping structures", ["structures=[{name: a, min: [0.5, 0], max: [0.7, 0.2]}, "
                                "{name: b, min: [0.6, 0], max: [0.8, 0.2]}]"], "structures[1]", "overlaps"),
    ("water with no container", _set(["tank", "min"], DELETE), "tank", "water needs a container"),
    ("particle count beyond memory", ["resolution.dx=1e-5"], "resolution.dx", "increase dx"),
    ("density band not around 1", ["guards.density_band=[1.2, 2.0]"], "guards.density_band", "low < 1 < high"),
    ("max_penetrations negative", ["guards.max_penetrations=-1"], "guards.max_penetrations",
     "expected an integer in [0, inf] or null"),
    ("paddle stroke behind the tank wall", _set(["wavemakers"], [PISTON]), "wavemakers[0].limits.stroke",
     "behind the tank wall"),
    ("script beyond the stroke", _set(["wavemakers"], [{**PISTON, "x": 0.3, "script": {**SINE, "period": 0.2},
                                                        "limits": {"stroke": 0.1}}]),
     "wavemakers[0].script", "beyond limits.stroke"),
    ("unknown script kind", _set(["wavemakers"], [{**PISTON, "x": 0.3, "script": {"kind": "tsunami"}}]),
     "wavemakers[0].script.kind", "one of none, sine, segments, solitary"),
    ("gauge outside the tank", ["measurements.gauges[0].x=2.0"], "measurements.gauges[0].x", "outside the tank"),
    ("probe outside the domain", ["measurements.probes=[{name: p, point: [5.0, 0.1]}]"],
     "measurements.probes[0].point", "outside the domain"),
    ("duplicate gauge names", ["measurements.gauges=[{name: g, x: 0.2}, {name: g, x: 0.4}]"],
     "measurements.gauges[1].name", "is used twice"),
    ("name not usable in a topic", ["measurements.gauges[0].name=my gauge"], "measurements.gauges[0].name",
     "use letters, digits and _"),
    ("bool for a number", ["physics.alpha=true"], "physics.alpha", "expected a number in [0, 2]"),
    ("override without =", ["physics.alpha"], "physics.alpha", "an override is key.path=value"),
    ("override path that does not exist", ["fluid[5].max=[1, 2]"], "fluid[5].max", "does not exist"),
    ("unknown wall", ["tank.walls=[bottom, roof]"], "tank.walls[1]", "expected one of 'bottom', 'left'"),
    ("slope of zero length", ["slopes=[{start: [0.5, 0], end: [0.5, 0]}]"], "slopes[0].end", "two distinct points"),
    ("no gravity and no c0", ["physics.gravity=0"], "physics.c0", "required when physics.gravity is 0"),
    ("negative gravity", ["physics.gravity=-9.81"], "physics.gravity", "expected a number in [0, 1000]"),
    ("section given as a number", _set(["physics"], 3), "physics", "expected a mapping of"),
    ("structure outside the domain", ["structures=[{name: s, min: [0.5, 0], max: [0.6, 9.0]}]"], "structures[0]",
     "lies outside the domain"),
]


def _doc_and_overrides(edit):
    doc = copy.deepcopy(BASE)
    if callable(edit):
        return edit(doc), []
    return doc, edit


@pytest.mark.parametrize("edit, field, allowed", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_refused_with_field_and_allowed(edit, field, allowed, tmp_path):
    doc, overrides = _doc_and_overrides(edit)
    with pytest.raises(SceneError) as err:
        load_scene(doc, overrides)
    problems = {}
    for f, msg in err.value.problems:
        problems[f] = problems.get(f, "") + msg + "; "
    assert field in problems, f"no problem names {field!r}: {err.value.problems}"
    assert allowed in problems[field], problems[field]
    # the headless run refuses it the same way, before the output folder exists
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(doc))
    out = tmp_path / "out"
    with pytest.raises(SceneError):
        run(path, out, overrides, progress=False)
    assert not out.exists()


def test_there_are_at_least_25_cases():
    assert len(CASES) >= 25


def test_base_scene_is_valid():
    load_scene(copy.deepcopy(BASE))


@pytest.mark.parametrize("text, allowed", [("name: [unclosed", "is not valid YAML"),
                                           ("- just\n- a list\n", "a scene is a YAML mapping, got list")])
def test_bad_files(tmp_path, text, allowed):
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    with pytest.raises(SceneError, match=allowed):
        load_scene(path)
    with pytest.raises(SceneError, match="does not exist"):
        load_scene(tmp_path / "missing.yaml")


def test_unstable_dt_runs_only_when_allowed_and_warns():
    from sph_ros.scene.checks import UnstableDtWarning

    with pytest.raises(SceneError, match="exceeds the stability limit"):
        load_scene(copy.deepcopy(BASE), ["time.dt=0.01"])
    with pytest.warns(UnstableDtWarning, match="running anyway"):
        load_scene(copy.deepcopy(BASE), ["time.dt=0.01", "time.allow_unstable_dt=true"])
