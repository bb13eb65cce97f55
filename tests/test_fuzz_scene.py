"""Fuzz the scene loader (hypothesis, a bounded number of examples): whatever the document, the
file text or the overrides, nothing but SceneError comes out of load_scene."""
import copy

from hypothesis import HealthCheck, given, settings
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
