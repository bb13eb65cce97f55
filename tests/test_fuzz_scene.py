"""Fuzz the scene loader (hypothesis, a bounded number of examples): whatever the document, the file's
text or bytes (any encoding, size, nesting, alias graph, duplicate keys), the overrides or the names,
nothing but SceneError comes out of load_scene, and an accepted name is a valid ROS topic name."""
import copy

import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from sph_ros.scene import SceneError, load_scene
from sph_ros.scene.schema import SCHEMA
from tests.test_bad_input import BASE

KEYS = sorted({k for sec in SCHEMA.values() if isinstance(sec, dict) for k in sec} | set(SCHEMA) | {"kind", "x"})
SCALARS = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                    st.text(max_size=8), st.sampled_from(["sine", "none", "cubic_spline", "bottom", "1e-3"]))
VALUES = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.sampled_from(KEYS) | st.text(max_size=5), inner, max_size=4)),
    max_leaves=12)
FUZZ = settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _load(doc, overrides=()):
    try:
        load_scene(doc, overrides)
    except SceneError:
        pass


def _paths(doc, prefix=()):
    """Every path into the document (keys and list indices)."""
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, prefix + (i,))


PATHS = [p for p in _paths(BASE) if p]


@FUZZ
@given(st.dictionaries(st.sampled_from(KEYS), VALUES, max_size=8))
def test_random_documents(doc):
    _load(doc)


@FUZZ
@given(st.lists(st.tuples(st.sampled_from(PATHS), VALUES), min_size=1, max_size=4))
@example(edits=[(("resolution", "dx"), "0\x1f")])  # str.strip() took the control character, float() did not
def test_valid_scene_with_random_fields(edits):
    doc = copy.deepcopy(BASE)
    for path, value in edits:
        node = doc
        try:
            for k in path[:-1]:
                node = node[k]
            node[path[-1]] = value
        except (KeyError, IndexError, TypeError):
            continue
    _load(doc)


@FUZZ
@given(st.lists(st.text(alphabet="abcdefghijklmnopqrstuvwxyz_.[]=0123456789-:{}, ", max_size=30), max_size=3))
def test_random_overrides(overrides):
    _load(copy.deepcopy(BASE), overrides)


@FUZZ
@given(st.text(max_size=200))
def test_random_file_text(tmp_path_factory, text):
    path = tmp_path_factory.mktemp("fuzz") / "scene.yaml"
    path.write_text(text)
    try:
        load_scene(path)
    except SceneError:
        pass


# --- the file's bytes: encodings, sizes, nesting, aliases, duplicate keys, names ----------------------------
FUZZ_FILES = settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
ENCODINGS = ["utf-8", "utf-8-sig", "latin-1", "cp1252", "utf-16", "utf-16-le", "utf-16-be", "utf-32"]
BASE_TEXT = yaml.safe_dump(BASE, sort_keys=False)


def _load_bytes(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("fuzz") / "scene.yaml"
    path.write_bytes(data)
    try:
        return load_scene(path)
    except SceneError as e:
        assert e.problems and all(isinstance(m, str) and m for _, m in e.problems)
        return e


@FUZZ_FILES
@given(st.binary(max_size=400))
def test_random_bytes(tmp_path_factory, data):
    _load_bytes(tmp_path_factory, data)


@FUZZ_FILES
@given(st.text(max_size=40), st.sampled_from(ENCODINGS), st.integers(0, len(BASE_TEXT)))
def test_scene_in_any_encoding(tmp_path_factory, insert, encoding, at):
    """The base scene with random text spliced in, saved in one of several encodings: UTF-8 loads or gets
    a YAML/field error; any other encoding that is not plain ASCII is refused as not UTF-8."""
    text = BASE_TEXT[:at] + insert + BASE_TEXT[at:]
    data = text.encode(encoding, errors="replace")
    out = _load_bytes(tmp_path_factory, data)
    if encoding.startswith("utf-16") or encoding == "utf-32":
        assert isinstance(out, SceneError) and ("UTF-16" in str(out) or "UTF-32" in str(out) or "NUL" in str(out))


@FUZZ_FILES
@given(st.integers(1, 5000), st.sampled_from(["[", "{a: ", "- "]))
def test_any_nesting_depth(tmp_path_factory, depth, opener):
    close = {"[": "]", "{a: ": "}", "- ": ""}[opener]
    if opener == "- ":
        text = "name:\n" + "".join("  " * (i + 1) + "-\n" for i in range(depth)) + "  " * (depth + 1) + "x\n"
    else:
        text = "name: " + opener * depth + "1" + close * depth + "\n"
    out = _load_bytes(tmp_path_factory, text.encode())
    assert isinstance(out, SceneError)
    if depth > 40:  # deep block lists outgrow the size limit first (their indent grows with the depth)
        assert "nested deeper than 32 levels" in str(out) or "larger than 256 KiB" in str(out)


@FUZZ_FILES
@given(st.lists(st.tuples(st.integers(1, 12), st.booleans()), min_size=1, max_size=12), st.sampled_from(KEYS))
def test_alias_graphs(tmp_path_factory, levels, key):
    """Chains of anchored lists of aliases of the level below (widths and self references drawn at
    random), used at some field: whatever the graph, a SceneError (never a blow-up in time or memory)."""
    lines = ["l0: &l0 [x]"]
    for i, (width, self_ref) in enumerate(levels, start=1):
        items = [f"*l{i - 1}"] * width + ([f"*l{i}"] if self_ref else [])
        lines.append(f"l{i}: &l{i} [{', '.join(items)}]")
    text = "\n".join(lines) + f"\n{key}: *l{len(levels)}\n" + BASE_TEXT
    out = _load_bytes(tmp_path_factory, text.encode())
    assert isinstance(out, SceneError)


@settings(max_examples=15, deadline=None)  # each example parses a quarter of a megabyte
@given(st.integers(-300, 300))
def test_sizes_around_the_limit(tmp_path_factory, delta):
    from sph_ros.scene.loader import MAX_BYTES

    pad = max(MAX_BYTES + delta - len(BASE_TEXT) - 2, 0)
    data = (BASE_TEXT + "#" + " " * pad + "\n").encode()
    out = _load_bytes(tmp_path_factory, data)
    if len(data) > MAX_BYTES:
        assert isinstance(out, SceneError) and "larger than" in str(out)
    else:
        assert not isinstance(out, SceneError)


@FUZZ_FILES
@given(st.lists(st.sampled_from(["rho0", "gravity", "alpha", "gamma", "xsph_eps"]), min_size=1, max_size=6))
def test_duplicate_keys_anywhere(tmp_path_factory, keys):
    text = BASE_TEXT + "physics:\n" + "".join(f"  {k}: 1.5\n" for k in keys)
    out = _load_bytes(tmp_path_factory, text.encode())
    if len(set(keys)) < len(keys):
        assert isinstance(out, SceneError) and "duplicate key" in str(out)
    else:
        assert not isinstance(out, SceneError) or "duplicate key" not in str(out)


@FUZZ_FILES
@given(st.text(max_size=70))
def test_every_accepted_name_is_a_valid_ros_topic(name):
    """A gauge, probe, structure or wavemaker name the loader accepts makes valid ROS 2 topic names
    (checked with rclpy's own validator); one it refuses is named in the error."""
    from rclpy.validate_full_topic_name import validate_full_topic_name

    doc = copy.deepcopy(BASE)
    doc["measurements"]["gauges"][0]["name"] = name
    doc["structures"] = [{"name": name, "min": [0.5, 0.0], "max": [0.6, 0.2]}]
    try:
        load_scene(doc)
    except SceneError as e:
        assert any(f == "measurements.gauges[0].name" for f, _ in e.problems), e.problems
        return
    for topic in (f"/sph/gauges/{name}", f"/sph/structures/{name}/wrench", f"/sph/wavemaker/{name}/command",
                  f"/sph/probes/{name}"):
        validate_full_topic_name(topic)
