"""Load a scene file, apply command-line overrides, validate it, and check its geometry.

Nothing in a document costs more than its checks: the file is read up to MAX_BYTES, it must be UTF-8,
and its YAML events are scanned (without building anything) for nesting depth, aliases, undefined or
recursive aliases and duplicate keys before PyYAML composes it. Aliases are never expanded: the
document is then copied into plain dicts and lists node by node, and the copy stops at MAX_NODES
nodes, so a few hundred bytes of nested aliases cannot grow into gigabytes.
"""
import os
import re

import yaml

from .checks import check_geometry
from .errors import SceneError
from .model import build_scene
from .profiles import apply_profile
from .schema import SCHEMA, validate

MAX_BYTES = 256 * 1024  # the largest shipped scene is 4.4 kB
MAX_DEPTH = 32  # nesting of mappings and lists (a scene needs 5)
MAX_ALIASES = 256  # alias uses (*name) in one document
MAX_NODES = 100_000  # nodes of the document once its aliases are followed

# YAML 1.2 numbers that YAML 1.1 (PyYAML) reads as strings: 1e-3, 3e-1, +2E5 (no dot before the exponent).
_FLOAT_12 = re.compile(r"^[-+]?(?:[0-9][0-9_]*)?\.?[0-9]*[eE][-+]?[0-9]+$")


class _Loader(yaml.SafeLoader):
    """SafeLoader (no Python tags) that reads YAML 1.2 floats (1e-3) as numbers."""


_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))


def load_scene(path_or_doc, overrides=(), max_memory=None):
    """Return the validated scene (a typed `Scene`, also readable as scene["physics"]["alpha"]) or
    raise SceneError naming every problem.

    overrides: "key.path=value" strings (value parsed as YAML), e.g. "physics.alpha=0.02",
    "fluid[0].max=[1, 2]"; they go through the same validation as the file.
    max_memory: bytes the run may use (default: checks.default_memory_budget(), a share of the RAM).
    """
    if isinstance(path_or_doc, (str, os.PathLike)):
        source = str(path_or_doc)
        doc = parse_yaml(read_text(path_or_doc), source)
    else:
        if hasattr(path_or_doc, "to_dict"):  # an already loaded Scene
            path_or_doc = path_or_doc.to_dict()
        doc, source = path_or_doc, "<dict>"
    if doc is None:
        raise SceneError([("", f"{source} is empty: a scene is a YAML mapping (name, dimensions, ...)")])
    if not isinstance(doc, dict):
        raise SceneError([("", f"{source}: a scene is a YAML mapping, got {type(doc).__name__}")])
    doc = plain_copy(doc, source)
    doc.pop("source", None)  # written by a previous load (Scene.to_dict), not a field of the file
    for item in overrides:
        _apply_override(doc, item)
    problems = []
    dim = doc.get("dimensions")
    if isinstance(dim, bool) or dim not in (2, 3):
        raise SceneError([("dimensions", f"{dim!r} is not allowed; expected one of 2, 3")])
    valid = validate(doc, SCHEMA, "", dim, problems)
    if problems:
        raise SceneError(problems)
    apply_profile(valid)  # the scheme fields left null get their profile's values before the model is built
    scene = build_scene(valid, source)
    problems = check_geometry(scene, max_memory=max_memory)
    if problems:
        raise SceneError(problems)
    return scene


def read_text(path):
    """The text of a scene file: at most MAX_BYTES, UTF-8 (a UTF-8 byte-order mark is allowed)."""
    source = str(path)
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise SceneError([("", f"scene file {source} does not exist")]) from None
    except IsADirectoryError:
        raise SceneError([("", f"{source} is a folder, not a scene file")]) from None
    except OSError as e:
        raise SceneError([("", f"cannot read {source}: {e.strerror or e}")]) from None
    if len(data) > MAX_BYTES:
        raise SceneError([("", f"{source} is larger than {MAX_BYTES // 1024} KiB, the most a scene file may be")])
    return decode(data, source)


def decode(data, source):
    for bom, name in ((b"\xff\xfe\x00\x00", "UTF-32"), (b"\x00\x00\xfe\xff", "UTF-32"), (b"\xff\xfe", "UTF-16"),
                      (b"\xfe\xff", "UTF-16")):
        if data.startswith(bom):
            raise SceneError([("", f"{source} is {name} text; scene files are UTF-8: save it as UTF-8")])
    if b"\x00" in data:
        k = data.index(b"\x00")
        line = data.count(b"\n", 0, k) + 1
        raise SceneError([("", f"{source} holds a NUL byte at offset {k} (line {line}): "
                               "binary data or UTF-16/32 text, not a UTF-8 YAML file")])
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise SceneError([("", f"{source} is not UTF-8 text: byte 0x{data[e.start]:02x} at offset {e.start} "
                               f"(line {line}) ({e.reason}); save it as UTF-8 (Latin-1 and Windows-1252 "
                               "files look like this)")]) from None


def parse_yaml(text, source):
    """YAML text -> Python objects, after the checks of scan_events; any failure is a SceneError."""
    scan_events(text, source)
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader)
    except yaml.YAMLError as e:
        raise SceneError([("", f"{source} is not valid YAML: {e}")]) from None
    except (ValueError, TypeError, OverflowError, RecursionError) as e:  # e.g. an integer of 5000 digits
        raise SceneError([("", f"{source}: a value cannot be read: {e}")]) from None


def scan_events(text, source):
    """Check the YAML event stream (no document is built): depth <= MAX_DEPTH, at most MAX_ALIASES
    alias uses, every alias defined before use and not inside its own anchor, no duplicate keys."""
    # one frame per open collection: [kind, anchor, state, height of its deepest child]; a list's state
    # is its index, a mapping's [keys seen, next node is a key, current key]
    stack = []
    anchors, open_anchors = {}, set()  # anchor -> height of its node (0: a scalar)
    aliases = 0

    def where():
        parts = []
        for kind, _, st, _height in stack:
            if kind == "map":
                if st[2] is not None:
                    parts.append(str(st[2]))
            else:
                parts.append(st)
        out = ""
        for p in parts:
            out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
        return out

    def fail(msg):
        raise SceneError([(where(), msg)])

    def value_started():
        """A collection starts: in a mapping it may only be a value, not a key."""
        if not stack:
            return
        kind, _, st, _height = stack[-1]
        if kind == "seq":
            return
        if st[1]:
            fail("mapping keys must be plain names, not a list or mapping")

    try:
        for ev in yaml.parse(text, Loader=_Loader):
            if isinstance(ev, yaml.AliasEvent):
                aliases += 1
                if aliases > MAX_ALIASES:
                    fail(f"more than {MAX_ALIASES} aliases (*name) in one scene")
                if ev.anchor in open_anchors:
                    fail(f"alias *{ev.anchor} refers to a node that contains it (a recursive alias)")
                if ev.anchor not in anchors:
                    fail(f"alias *{ev.anchor} is used before its anchor &{ev.anchor} is defined")
                if len(stack) + anchors[ev.anchor] > MAX_DEPTH:
                    fail(f"nested deeper than {MAX_DEPTH} levels (through alias *{ev.anchor})")
                if stack:
                    stack[-1][3] = max(stack[-1][3], anchors[ev.anchor])
                _child_done(stack, ev, fail, alias=True)
            elif isinstance(ev, yaml.ScalarEvent):
                if ev.anchor is not None:
                    anchors[ev.anchor] = 0
                _child_done(stack, ev, fail)
            elif isinstance(ev, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
                value_started()
                if len(stack) >= MAX_DEPTH:
                    fail(f"nested deeper than {MAX_DEPTH} levels")
                if ev.anchor is not None:
                    open_anchors.add(ev.anchor)
                kind = "seq" if isinstance(ev, yaml.SequenceStartEvent) else "map"
                stack.append([kind, ev.anchor, 0 if kind == "seq" else [set(), True, None], 0])
            elif isinstance(ev, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
                kind, anchor, _, height = stack.pop()
                if anchor is not None:
                    open_anchors.discard(anchor)
                    anchors[anchor] = height + 1
                if stack:
                    stack[-1][3] = max(stack[-1][3], height + 1)
                _child_done(stack, ev, fail, collection=True)
    except yaml.YAMLError as e:
        raise SceneError([("", f"{source} is not valid YAML: {e}")]) from None


def _child_done(stack, ev, fail, alias=False, collection=False):
    """Account for a finished child node of the innermost collection (a scalar, an alias or a collection)."""
    if not stack:
        return
    frame = stack[-1]
    kind, _, st = frame[0], frame[1], frame[2]
    if kind == "seq":
        frame[2] = st + 1
        return
    keys, is_key, _ = st
    if is_key:
        if alias or collection:
            fail("mapping keys must be plain names, not an alias, list or mapping")
        key = ev.value
        if key in keys and key != "<<":
            st[2] = key
            fail(f"duplicate key {key!r}: a key may appear once in a mapping (the last one would win silently)")
        keys.add(key)
        st[1], st[2] = False, key
    else:
        st[1] = True


def plain_copy(doc, source="<dict>"):
    """A copy of doc in fresh dicts and lists (no node shared between two places, so an override changes
    one field only), refusing more than MAX_NODES nodes or MAX_DEPTH levels; any other object is kept."""
    count = [0]

    def copy(x, depth, path):
        count[0] += 1
        if count[0] > MAX_NODES:
            raise SceneError([("", f"{source}: more than {MAX_NODES} values once its aliases are followed; "
                                   "a scene needs a few hundred")])
        if isinstance(x, (dict, list, tuple)) and depth >= MAX_DEPTH:
            raise SceneError([(path, f"nested deeper than {MAX_DEPTH} levels (or a mapping that contains itself)")])
        if isinstance(x, dict):
            return {k: copy(v, depth + 1, f"{path}.{k}" if path else str(k)) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [copy(v, depth + 1, f"{path}[{i}]") for i, v in enumerate(x)]
        return x

    return copy(doc, 0, "")


def _parse_path(key):
    parts = []
    for chunk in key.split("."):
        name, *idx = chunk.replace("]", "").split("[")
        if name:
            parts.append(name)
        parts += [int(i) for i in idx if i.lstrip("-").isdigit() and len(i) < 10]
    return parts


def _apply_override(doc, item):
    if not isinstance(item, str) or "=" not in item:
        raise SceneError([(str(item), "an override is key.path=value, e.g. physics.alpha=0.02")])
    key, raw = item.split("=", 1)
    key = key.strip()
    try:
        value = plain_copy(parse_yaml(raw, f"override {key}"), f"override {key}")
    except SceneError as e:  # name the field the override sets, then the place inside its value
        raise SceneError([(key + ("" if not f else f if f.startswith("[") else "." + f), m)
                          for f, m in e.problems]) from None
    parts = _parse_path(key)
    if not parts:
        raise SceneError([(key, "an override is key.path=value, e.g. physics.alpha=0.02")])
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
