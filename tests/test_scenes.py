"""Every shipped scene validates and runs headless; a scene builds only what it declares."""
import json
import sys

import pytest

from sph_ros.cli import main as cli_main
from sph_ros.io.topics import SceneTopics
from sph_ros.scene import SceneError, load_scene

from conftest import CONFIG, ROOT

SCENES = sorted(p for p in CONFIG.rglob("*.yaml") if "name:" in p.read_text() and "dimensions:" in p.read_text())
VALIDATION_SCENES = sorted((ROOT / "sph_ros" / "validation" / "scenes").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENES, ids=lambda p: str(p.relative_to(CONFIG)))
def test_shipped_scene_validates(path):
    scene = load_scene(path)
    assert scene["name"]


@pytest.mark.parametrize("name", ["dam_break_2d", "dam_break_3d", "still_water_2d", "wave_flume_deck_2d"])
def test_headless_run_writes_summary(name, tmp_path):
    out = tmp_path / name
    code = cli_main(["run", str(CONFIG / f"{name}.yaml"), "--out", str(out), "--t-end", "0.02", "--quiet"])
    summary = json.loads((out / "summary.json").read_text())
    assert code == 0 and summary["verdict"] == "stable"
    assert summary["particles"]["fluid"] > 0 and summary["steps"] > 0
    assert summary["sim_time_s"] == pytest.approx(0.02, abs=summary["last_dt_s"])
    assert (out / "log" / "metadata.yaml").exists() and (out / "recording.rrd").exists()


def test_scene_declares_what_is_built():
    """No wavemaker: no command topic, no joint states; no structure: no wrench; 2D: no 3D kernels."""
    dam = load_scene(CONFIG / "dam_break_2d.yaml")
    topics = [t for t, _, _ in SceneTopics(dam).published()]
    assert SceneTopics(dam).subscribed() == []
    assert not any("wrench" in t or "wavemaker" in t for t in topics)
    flume = SceneTopics(load_scene(CONFIG / "wave_flume_deck_2d.yaml"))
    assert [t for t, _, _ in flume.subscribed()] == ["/sph/wavemaker/piston/command"]
    assert "/sph/structures/deck/wrench" in [t for t, _, _ in flume.published()]


def test_2d_run_never_imports_3d_kernels(tmp_path):
    import subprocess
    code = ("import sys; from sph_ros.run import run; "
            f"run('{CONFIG / 'dam_break_2d.yaml'}', '{tmp_path}', ['output.mcap=false', 'output.rerun=false'], 0.002,"
            " progress=False); print('sph_ros.core.pairs3d' in sys.modules, 'sph_ros.core.pairs2d' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.split()[-2:] == ["False", "True"]


def test_override_goes_through_validation():
    with pytest.raises(SceneError, match=r"physics\.alpha.*out of range"):
        load_scene(CONFIG / "dam_break_2d.yaml", ["physics.alpha=-1"])
    scene = load_scene(CONFIG / "dam_break_2d.yaml", ["physics.alpha=0.02", "fluid[0].max=[0.1, 0.2]"])
    assert scene["physics"]["alpha"] == 0.02 and scene["fluid"][0]["max"] == [0.1, 0.2]


def test_bad_scene_writes_nothing(tmp_path):
    out = tmp_path / "never"
    code = cli_main(["run", str(CONFIG / "dam_break_2d.yaml"), "--out", str(out), "--set", "resolution.dx=0"])
    assert code == 2 and not out.exists()


# --- the typed model and its JSON Schema, both generated from SCHEMA --------------------------------------
def _walk(spec, value, path=""):
    """(path, spec, value) of every field of a typed scene, following SCHEMA."""
    from sph_ros.scene.schema import ListOf, OneOf

    if isinstance(spec, dict):
        for k, sub in spec.items():
            yield from _walk(sub, getattr(value, k), f"{path}.{k}" if path else k)
    elif isinstance(spec, ListOf):
        for i, v in enumerate(value):
            yield from _walk(spec.item, v, f"{path}[{i}]")
    elif isinstance(spec, OneOf):
        yield path + ".kind", spec, value.kind
        yield from _walk(spec.variants[value.kind], value, path)
    else:
        yield path, spec, value


@pytest.mark.parametrize("path", [p for p in SCENES if "structures" in p.read_text()][:3]
                         + [CONFIG / "dam_break_3d.yaml"], ids=lambda p: p.name)
def test_typed_model_has_every_schema_field_both_ways(path):
    from sph_ros.scene.schema import SCHEMA, F

    scene = load_scene(path)
    n = 0
    for field, spec, value in _walk(SCHEMA, scene):
        n += 1
        node = scene
        for part in field.replace("]", "").replace("[", ".").split("."):
            node = node[int(part)] if part.isdigit() else node[part]  # the old way: a mapping
        assert node == value, field
        if isinstance(spec, F) and value is not None and not spec.choices:
            assert isinstance(value, spec.typ), (field, value)
    assert n > 45
    assert scene.source == str(path) and scene["source"] == str(path)
    assert json.loads(json.dumps(scene.to_dict()))["resolution"] == dict(scene.resolution)
    again = load_scene(scene.to_dict())  # a typed scene's plain form loads to the same scene
    assert again.to_dict() == {**scene.to_dict(), "source": "<dict>"}


def test_typed_model_classes():
    from sph_ros.scene import model

    scene = load_scene(CONFIG / "wave_flume_deck_2d.yaml")
    assert isinstance(scene, model.Scene) and isinstance(scene.resolution, model.Resolution)
    assert isinstance(scene.structures[0], model.Box) and scene.structures[0].kind == "box"
    assert isinstance(scene.wavemakers[0], model.Wavemaker)
    assert type(scene.wavemakers[0].script).__name__ == "SineScript"
    assert scene.wavemakers[0]["script"]["kind"] == "sine"
    assert "dx" in scene.resolution and "nope" not in scene.resolution and scene.physics.get("nope", 1) == 1
    with pytest.raises(KeyError):
        scene["nope"]
    hints = model.Resolution.__annotations__
    assert hints["dx"] is float and hints["boundary_layers"] is int


def test_json_schema_is_current():
    from sph_ros.scene import jsonschema

    assert jsonschema.PATH.read_text() == jsonschema.text(), "SCHEMA changed: run `sph-ros schema --write`"


def test_every_scene_file_references_the_schema_and_passes_it():
    import jsonschema
    import yaml

    from sph_ros.scene import jsonschema as js
    from sph_ros.scene.loader import _Loader

    validator = jsonschema.Draft202012Validator(json.loads(js.PATH.read_text()))
    assert VALIDATION_SCENES
    for path in SCENES + VALIDATION_SCENES:
        first = path.read_text().splitlines()[0]
        assert first.startswith("# yaml-language-server: $schema="), path
        assert (path.parent / first.split("=", 1)[1]).resolve() == js.PATH.resolve(), path
        errors = [e.message for e in validator.iter_errors(yaml.load(path.read_text(), Loader=_Loader))]
        assert not errors, (path, errors)


@pytest.mark.parametrize("edit, where", [
    (("resolution", "dx", 0.0), "exclusiveMinimum"), (("resolution", "kernel", "wendland"), "enum"),
    (("physics", "alpah", 0.1), "additionalProperties"), (("measurements", "gauges", [{"name": "1g", "x": 0.5}]),
                                                          "pattern"),
    (("structures", None, [{"kind": "cylinder", "name": "c", "center": [0, 0]}]), "oneOf"),
])
def test_json_schema_refuses_what_the_loader_refuses(edit, where):
    import jsonschema

    from sph_ros.scene import jsonschema as js
    from tests.test_bad_input import BASE

    doc = json.loads(json.dumps(BASE))
    section, key, value = edit
    if key is None:
        doc[section] = value
    else:
        doc.setdefault(section, {})[key] = value
    with pytest.raises(SceneError):
        load_scene(doc)
    errors = list(jsonschema.Draft202012Validator(js.json_schema()).iter_errors(doc))
    assert errors and any(where == e.validator for e in errors), [(e.validator, e.message) for e in errors]


@pytest.mark.parametrize("overrides,cfl", [
    (["physics.profile=seed"], 0.2),
    (["physics.profile=modern"], 0.3),
    (["physics.profile=modern", "time.integrator=verlet"], 0.2),  # Verlet's leapfrog: stable to 0.2 h/c0
    (["physics.profile=modern", "time.integrator=verlet", "time.cfl=0.25"], 0.25),  # the scene's own wins
])
def test_the_profiles_cfl_stays_within_the_integrators_limit(overrides, cfl):
    scene = load_scene(CONFIG / "still_water_2d.yaml", overrides)
    assert scene["time"]["cfl"] == cfl
