"""Load a scene file, apply command-line overrides, validate it, and check its geometry."""
from pathlib import Path

import yaml

from .checks import check_geometry
from .errors import SceneError
from .profiles import apply_profile
from .schema import SCHEMA, validate


def load_scene(path_or_doc, overrides=()):
    """Return the validated scene (a dict with every default filled in) or raise SceneError.

    overrides: "key.path=value" strings (value parsed as YAML), e.g. "physics.alpha=0.02",
    "fluid[0].max=[1, 2]"; they go through the same validation as the file.
    """
    if isinstance(path_or_doc, dict):
        doc, source = path_or_doc, "<dict>"
    else:
        source = str(path_or_doc)
        try:
            doc = yaml.safe_load(Path(path_or_doc).read_text())
        except FileNotFoundError:
            raise SceneError([("", f"scene file {source} does not exist")]) from None
        except yaml.YAMLError as e:
            raise SceneError([("", f"{source} is not valid YAML: {e}")]) from None
    if not isinstance(doc, dict):
        raise SceneError([("", f"{source}: a scene is a YAML mapping, got {type(doc).__name__}")])
    doc = _copy(doc)
    for item in overrides:
        _apply_override(doc, item)
    problems = []
    dim = doc.get("dimensions")
    if dim not in (2, 3):
        raise SceneError([("dimensions", f"{dim!r} is not allowed; expected one of 2, 3")])
    scene = validate(doc, SCHEMA, "", dim, problems)
    if problems:
        raise SceneError(problems)
    apply_profile(scene)
    problems = check_geometry(scene)
    if problems:
        raise SceneError(problems)
    scene["source"] = source
    return scene


def _copy(x):
    if isinstance(x, dict):
        return {k: _copy(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_copy(v) for v in x]
    return x


def _parse_path(key):
    parts = []
    for chunk in key.split("."):
        name, *idx = chunk.replace("]", "").split("[")
        if name:
            parts.append(name)
        parts += [int(i) for i in idx if i.lstrip("-").isdigit()]
    return parts


def _apply_override(doc, item):
    if "=" not in item:
        raise SceneError([(item, "an override is key.path=value, e.g. physics.alpha=0.02")])
    key, raw = item.split("=", 1)
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as e:
        raise SceneError([(key, f"override value {raw!r} is not valid YAML: {e}")]) from None
    parts = _parse_path(key.strip())
    node = doc
    for i, part in enumerate(parts[:-1]):
        nxt = parts[i + 1]
        try:
            if isinstance(part, int):
                node = node[part]
            else:
                node = node.setdefault(part, [] if isinstance(nxt, int) else {})
        except (IndexError, KeyError, TypeError, AttributeError):
            raise SceneError([(key, f"override path does not exist in the scene (at {part!r})")]) from None
    try:
        node[parts[-1]] = value
    except (IndexError, TypeError):
        raise SceneError([(key, "override path does not exist in the scene")]) from None
