"""Malformed scenes and overrides: each is refused before anything is written, with an error that
names the field and says what is allowed."""
import copy
import os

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
    # accepted but wrong before: now refused
    ("overlapping fluid blocks", ["fluid=[{min: [0, 0], max: [0.3, 0.3]}, {min: [0.2, 0], max: [0.5, 0.2]}]"],
     "fluid[1]", "overlaps fluid[0]"),
    ("fluid outside a given domain", ["domain={min: [0, 0], max: [0.2, 0.6]}"], "fluid[0]", "lies outside the domain"),
    ("3D gauge outside the tank's y range", lambda doc: _three_d(measurements={"gauges": [
        {"name": "g", "x": 0.5, "y": 0.45}]}), "measurements.gauges[0].y", "is outside the tank [0.0, 0.3]"),
    ("2D gauge given a y", ["measurements.gauges[0].y=0.2"], "measurements.gauges[0].y", "a 2D scene has no y"),
    # names that become ROS topic names
    ("name with a non-ASCII letter", ["measurements.gauges[0].name=jauge_\u00e9"], "measurements.gauges[0].name",
     "use letters, digits and _"),
    ("name with a leading digit", ["measurements.gauges[0].name=1st"], "measurements.gauges[0].name",
     "starting with a letter"),
    ("name with a leading underscore", ["measurements.gauges[0].name=_g"], "measurements.gauges[0].name",
     "starting with a letter"),
    ("name longer than a topic token may be", ["measurements.gauges[0].name=" + "g" * 65],
     "measurements.gauges[0].name", "at most 64 characters"),
    ("structure name with a dash", ["structures=[{name: deck-1, min: [0.5, 0], max: [0.6, 0.2]}]"],
     "structures[0].name", "it names a ROS topic"),
    ("wavemaker name with a slash", _set(["wavemakers"], [{**PISTON, "name": "a/b", "x": 0.3}]),
     "wavemakers[0].name", "use letters, digits and _"),
    # cost before validation
    ("slope far outside the domain", ["slopes=[{start: [-1e5, 0], end: [1e5, 0]}]"], "slopes[0].start",
     "lies outside the domain"),
    ("sample_every at the smallest double", ["output.sample_every=5e-324"], "output.sample_every",
     "expected a number in [1e-09, 1e+06]"),
    ("particles_every zero", ["output.particles_every=0"], "output.particles_every", "expected a number in [1e-09"),
    ("structure with its own tiny dx beyond memory", ["structures=[{name: s, min: [0.5, 0], max: [0.6, 0.2], "
                                                      "dx: 1e-8}]"], "structures[0]", "increase its dx"),
    ("domain whose cell grid is beyond memory", ["domain={min: [-1e4, -1e4], max: [1e4, 1e4]}"], "domain",
     "the cell grid of the domain"),
    ("more list entries than allowed", ["measurements.gauges=[" + ", ".join(f"{{name: g{i}, x: 0.5}}"
                                                                           for i in range(1001)) + "]"],
     "measurements.gauges", "has 1001 entries; at most 1000"),
    # a scene that would hold no fluid
    ("dx larger than the fluid block", ["resolution.dx=0.4"], "fluid", "no lattice point fits in a block"),
    ("fluid inside a filled structure", ["structures=[{name: s, min: [0, 0], max: [0.35, 0.35], hollow: false}]"],
     "fluid", "structures[0] 's'"),
    ("piston beyond the water", _set(["wavemakers"], [{**PISTON, "x": 0.5, "limits": {"stroke": 0.1}}]), "fluid",
     "behind wavemakers[0] 'paddle'"),
    ("override value with a recursive alias", ["fluid=&a [*a]"], "fluid[0]", "recursive alias"),
]


def _three_d(**changes):
    doc = {"name": "bad_input_3d", "dimensions": 3, "resolution": {"dx": 0.05}, "time": {"t_end": 0.1},
           "tank": {"min": [0, 0, 0], "max": [1.0, 0.3, 0.6]}, "fluid": [{"min": [0, 0, 0], "max": [0.3, 0.3, 0.3]}],
           "output": {"mcap": False, "rerun": False}}
    return {**doc, **changes}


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


def test_mdbc_first_order_without_density_diffusion_warns():
    """docs/stability.md: under mDBC's first-order interpolation with no density diffusion still water starts
    to move (18 % of sqrt(g H) under the seed's scheme); such a scene loads, with a warning that says what to
    use instead. The default interpolation without density diffusion (shepard) does not warn."""
    import warnings

    from sph_ros.scene.checks import SchemeWarning

    with pytest.warns(SchemeWarning, match="shepard"):
        load_scene(copy.deepcopy(BASE), ["boundary.method=mdbc", "physics.profile=seed",
                                         "boundary.interpolation=first_order"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", SchemeWarning)
        load_scene(copy.deepcopy(BASE), ["boundary.method=mdbc", "physics.profile=seed"])
        load_scene(copy.deepcopy(BASE), ["boundary.method=mdbc", "physics.profile=modern"])
        load_scene(copy.deepcopy(BASE), ["physics.profile=seed"])


@pytest.mark.parametrize("overrides,layout,interpolation", [
    (["physics.profile=seed"], "staggered", "shepard"),  # dbc: the profile's layout
    (["physics.profile=seed", "boundary.method=mdbc"], "lattice", "shepard"),
    (["physics.profile=seed", "boundary.method=mdbc", "physics.density_diffusion=0.1"], "lattice", "first_order"),
    (["physics.profile=modern", "boundary.method=mdbc"], "lattice", "first_order"),
    (["physics.profile=modern", "boundary.method=mdbc", "physics.density_diffusion=0"], "lattice", "shepard"),
    (["physics.profile=seed", "boundary.method=mdbc", "boundary.layout=staggered",
      "boundary.interpolation=first_order", "physics.density_diffusion=0.1"], "staggered", "first_order"),
])
def test_mdbc_layout_and_interpolation_defaults(overrides, layout, interpolation):
    """scene/profiles.py: under mDBC a null layout is lattice and a null interpolation follows the density
    diffusion (first_order with it, shepard without); a field the scene sets is its own."""
    sc = load_scene(copy.deepcopy(BASE), overrides)
    assert (sc.boundary.layout, sc.boundary.interpolation) == (layout, interpolation)


# --- the file itself: size, encoding, duplicate keys, aliases, depth ------------------------------------
def _refused_file(tmp_path, data, *expected):
    path = tmp_path / "scene.yaml"
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    with pytest.raises(SceneError) as err:
        load_scene(path)
    text = str(err.value)
    for e in expected:
        assert e in text, text
    out = tmp_path / "out"
    with pytest.raises(SceneError):
        run(path, out, progress=False)
    assert not out.exists()
    return err.value


BASE_TEXT = yaml.safe_dump(BASE, sort_keys=False)


@pytest.mark.parametrize("data, expected", [
    (BASE_TEXT.replace("bad_input_base", "b\u00e4se").encode("latin-1"), ["is not UTF-8 text: byte 0xe4", "line 1"]),
    (BASE_TEXT.encode("utf-16"), ["is UTF-16 text; scene files are UTF-8"]),
    (BASE_TEXT.encode("utf-16-le"), ["holds a NUL byte", "not a UTF-8 YAML file"]),
    (BASE_TEXT.encode("utf-32"), ["is UTF-32 text"]),
    (bytes(range(256)) * 4, ["holds a NUL byte"]),
    (b"\x89PNG\r\n\x1a\n" + b"\xff" * 100, ["is not UTF-8 text"]),
], ids=["latin-1", "utf-16 with BOM", "utf-16 without BOM", "utf-32", "binary", "png"])
def test_file_not_utf8(tmp_path, data, expected):
    _refused_file(tmp_path, data, *expected)


def test_utf8_with_bom_is_read(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + BASE_TEXT.encode())
    assert load_scene(path).name == "bad_input_base"


def test_file_too_large(tmp_path):
    from sph_ros.scene.loader import MAX_BYTES

    err = _refused_file(tmp_path, BASE_TEXT + "#" * MAX_BYTES + "\n", "larger than 256 KiB")
    assert err.problems[0][0] == ""


@pytest.mark.parametrize("text, field", [
    (BASE_TEXT + "name: again\n", "name"),
    (BASE_TEXT.replace("resolution:\n  dx: 0.02\n", "resolution:\n  dx: 0.02\n  dx: 0.04\n"), "resolution.dx"),
    (BASE_TEXT.replace("  - name: g1\n", "  - name: g1\n    name: g2\n"), "measurements.gauges[0].name"),
])
def test_duplicate_keys_are_refused(tmp_path, text, field):
    err = _refused_file(tmp_path, text, "duplicate key", "the last one would win silently")
    assert err.problems[0][0] == field


def test_merge_keys_are_not_duplicates(tmp_path):
    # `<<: *base` then a key of its own is YAML's way to override a mapping; it stays allowed
    text = BASE_TEXT.replace("resolution:\n  dx: 0.02\n", "defaults: &d {dx: 0.05, h_over_dx: 1.3}\n"
                             "resolution:\n  <<: *d\n  dx: 0.02\n")
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    with pytest.raises(SceneError, match="defaults: unknown field"):  # the anchor's holder is no field of a scene
        load_scene(path)
    path.write_text(text.replace("defaults: &d {dx: 0.05, h_over_dx: 1.3}\n", "").replace(
        "  <<: *d\n", "  <<: {dx: 0.05, h_over_dx: 1.3}\n"))
    assert load_scene(path).resolution.dx == 0.02


def _laughs(levels, width):
    """A 'billion laughs' document: each level an anchored list of `width` aliases of the one below."""
    lines = ["a0: &a0 [lol]"] + [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * width)}]" for i in range(1, levels)]
    return "\n".join(lines) + f"\nname: *a{levels - 1}\ndimensions: 2\n"


@pytest.mark.parametrize("text, expected", [
    (_laughs(9, 9), "more than 100000 values once its aliases are followed"),  # 9^8 = 43 M nodes
    (_laughs(40, 2), "nested deeper than 32 levels"),
    ("\n".join(f"k{i}: &k{i} [1]" for i in range(300)) + "\nx: [" + ", ".join(f"*k{i}" for i in range(300)) + "]\n",
     "more than 256 aliases"),
    ("fluid: &a [*a]\n", "recursive alias"),
    ("fluid: &a {min: *a}\n", "recursive alias"),
    ("fluid: [*nowhere]\n", "used before its anchor &nowhere is defined"),
    ("name: " + "[" * 10000 + "]" * 10000 + "\n", "nested deeper than 32 levels"),
    ("name: " + "{a: " * 5000 + "1" + "}" * 5000 + "\n", "nested deeper than 32 levels"),
    ("? [a, b]\n: 1\n", "mapping keys must be plain names"),
    ("dimensions: 1" + "0" * 5000 + "\n", "a value cannot be read"),
    ("", "is empty"),
    ("---\nname: a\n---\nname: b\n", "is not valid YAML"),
], ids=["billion laughs", "deep aliases", "many aliases", "self alias", "self alias in a map", "undefined alias",
        "deep lists", "deep maps", "complex key", "huge integer", "empty", "two documents"])
def test_documents_that_would_cost_before_any_check(tmp_path, text, expected):
    _refused_file(tmp_path, text, expected)


def test_numbers_are_numbers_in_every_context(tmp_path):
    """YAML 1.2 reads 3e-1 as a number where PyYAML (YAML 1.1) gave a string: a point and a scalar accept
    the same spellings, in a file, in an override and in a dict."""
    path = tmp_path / "scene.yaml"
    path.write_text(BASE_TEXT.replace("max:\n    - 0.3\n    - 0.3", "max: [3e-1, 0.3]").replace("dx: 0.02", "dx: 2E-2"))
    sc = load_scene(path)
    assert sc.fluid[0].max == [0.3, 0.3] and sc.resolution.dx == 0.02
    assert load_scene(copy.deepcopy(BASE), ["fluid[0].max=[3e-1, 0.3]"]).fluid[0].max == [0.3, 0.3]
    doc = copy.deepcopy(BASE)
    doc["fluid"][0]["max"] = ["3e-1", 0.3]
    doc["resolution"]["dx"] = "2e-2"
    sc = load_scene(doc)
    assert sc.fluid[0].max == [0.3, 0.3] and sc.resolution.dx == 0.02
    with pytest.raises(SceneError, match=r"fluid\[0\]\.max\[0\]: expected a finite number, got 'x'"):
        load_scene(copy.deepcopy(BASE), ["fluid[0].max=[x, 0.3]"])


# --- the memory budget: every source counted, the largest named -------------------------------------
def _walls_off(**resolution):
    return ["tank.walls=[]", "fluid[0]={min: [0.3, 0.0], max: [0.4, 0.1]}"] + [
        f"resolution.{k}={v}" for k, v in resolution.items()]


@pytest.mark.parametrize("overrides, field, part", [
    (["fluid[0].max=[1.0, 0.6]", "measurements.gauges=[]"], "resolution.dx", "the fluid"),
    (["structures=[{name: s, min: [0.5, 0], max: [0.6, 0.2], dx: 1e-4}]"], "structures[0]", "structures[0] 's'"),
    (_walls_off(boundary_dx=0.005) + ["slopes=[{start: [0, 0], end: [1.0, 0.5]}]"], "slopes[0]", "slopes[0]"),
    (_walls_off(boundary_dx=0.005) + ["wavemakers=[{name: p, x: 0.1, limits: {stroke: 0.05}}]"], "wavemakers[0]",
     "wavemakers[0] 'p'"),
    (["domain={min: [-50, -50], max: [50, 50]}"], "domain", "the cell grid of the domain"),
])
def test_memory_budget_names_the_largest_part(overrides, field, part):
    with pytest.raises(SceneError) as err:
        load_scene(copy.deepcopy(BASE), overrides, max_memory=1.0)
    (f, msg), = err.value.problems
    assert f == field and f"the largest part is {part}" in msg and "more than the 9.31e-10 GiB it may use" in msg


def test_memory_budget_counts_the_neighbour_list():
    doc = {"name": "nl", "dimensions": 3, "resolution": {"dx": 0.02, "h_over_dx": 3.0}, "time": {"t_end": 0.1},
           "tank": {"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]}, "fluid": [{"min": [0, 0, 0], "max": [0.4, 0.4, 0.4]}]}
    with pytest.raises(SceneError, match=r"resolution\.h_over_dx: .*the largest part is the neighbour list"):
        load_scene(doc, max_memory=1.0)


def test_memory_parts_grow_with_what_they_count():
    from sph_ros.scene.checks import memory_parts

    def part(overrides, field):
        return {f: b for f, _, _, b in memory_parts(load_scene(copy.deepcopy(BASE), overrides))}[field]

    slope = "slopes=[{{start: [0, 0], end: [{x}, 0.3]}}]"
    assert part([slope.format(x=0.9)], "slopes[0]") > 1.5 * part([slope.format(x=0.45)], "slopes[0]")
    box = "structures=[{{name: s, min: [0.5, 0], max: [0.6, 0.2], dx: {dx}}}]"
    assert part([box.format(dx=0.005)], "structures[0]") == pytest.approx(
        2 * part([box.format(dx=0.01)], "structures[0]"))  # 2D faces: particles ~ 1 / dx
    filled = box.format(dx="0.01, hollow: false")
    assert part([filled], "structures[0]") > part([box.format(dx=0.01)], "structures[0]")


def test_default_budget_is_a_share_of_the_memory_available(monkeypatch):
    from sph_ros.scene import checks

    assert 0 < checks.default_memory_budget() < os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    monkeypatch.setattr(checks, "default_memory_budget", lambda: 1.0)
    with pytest.raises(SceneError, match="--max-memory"):
        load_scene(copy.deepcopy(BASE))


@pytest.mark.parametrize("text, value", [("8G", 8 * 2 ** 30), ("512 MiB", 512 * 2 ** 20), ("2e9", 2e9),
                                         ("1.5k", 1536.0)])
def test_parse_size(text, value):
    from sph_ros.scene.checks import parse_size

    assert parse_size(text) == value


@pytest.mark.parametrize("text", ["", "8X", "-1G", "0", "inf", "nanG"])
def test_parse_size_refuses(text):
    from sph_ros.scene.checks import parse_size

    with pytest.raises(ValueError):
        parse_size(text)


def test_max_memory_option_refuses_before_anything_is_written(tmp_path, capsys):
    from sph_ros.cli import main as cli_main

    path = tmp_path / "scene.yaml"
    path.write_text(BASE_TEXT)
    out = tmp_path / "out"
    assert cli_main(["run", str(path), "--out", str(out), "--max-memory", "1k"]) == 2
    assert "more than the 9.54e-07 GiB it may use (--max-memory)" in capsys.readouterr().err
    assert not out.exists()
    with pytest.raises(SystemExit) as e:
        cli_main(["run", str(path), "--out", str(out), "--max-memory", "lots"])
    assert e.value.code == 2 and not out.exists()
