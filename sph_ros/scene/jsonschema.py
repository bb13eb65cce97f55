"""The JSON Schema of scene files, generated from SCHEMA (scene/schema.py), for editors: with the YAML
language server (VS Code's YAML extension, and others), a scene file whose first line is

    # yaml-language-server: $schema=<relative path to sph_ros/scene/scene.schema.json>

gets completion, hover text and checks of types, ranges, choices and names as it is typed.

The loader stays the judge (cross-field checks, the memory budget, and the exact messages are its);
the schema says what each field is. `sph-ros schema --write` regenerates the shipped file after
SCHEMA changes (a test checks that it is current).
"""
import json
from pathlib import Path

from .profiles import PROFILES
from .schema import REQUIRED, SCHEMA, F, ListOf, OneOf, Vec

PATH = Path(__file__).with_name("scene.schema.json")
ID = "https://github.com/sph-ros/sph_ros/scene.schema.json"
TYPES = {float: "number", int: "integer", bool: "boolean", str: "string"}
PROFILED = {key for fields in PROFILES.values() for key in fields}  # (section, field) a profile fills when null
NULL_MEANS = {  # fields whose null apply_profile resolves otherwise (scene/profiles.py)
    ("boundary", "layout"): "null: lattice under boundary.method mdbc, else the value of physics.profile",
    ("boundary", "interpolation"): "null: first_order with density diffusion, shepard without",
}


def json_schema():
    """The schema as a dict (JSON Schema draft 2020-12)."""
    out = _section(SCHEMA, "")
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": ID,
            "title": "sph_ros scene",
            "description": "A scene file of sph_ros (SI units; z up; a 2D scene lives in the x-z plane). "
                           "Generated from sph_ros/scene/schema.py.", **out}


def _section(spec, path):
    props, required = {}, []
    for key, sub in spec.items():
        props[key] = _node(sub, f"{path}.{key}" if path else key)
        if getattr(sub, "default", None) is REQUIRED:
            required.append(key)
    out = {"type": "object", "properties": props, "additionalProperties": False}
    if required:
        out["required"] = required
    return out


def _node(spec, path):
    if isinstance(spec, dict):
        return _section(spec, path)
    if isinstance(spec, ListOf):
        out = {"type": "array", "items": _node(spec.item, path + "[]")}
        if spec.min_len:
            out["minItems"] = spec.min_len
        if spec.max_len:
            out["maxItems"] = spec.max_len
        if spec.default:
            out["default"] = spec.default
        return out
    if isinstance(spec, OneOf):
        variants = []
        for kind, fields in spec.variants.items():
            v = _section(fields, path)
            v["properties"] = {"kind": {"const": kind}, **v["properties"]}
            if kind != spec.default_kind:
                v["required"] = ["kind"] + v.get("required", [])
            variants.append(v)
        out = {"oneOf": variants}
        if spec.default not in (REQUIRED, None):
            out["default"] = spec.default
        return out
    if isinstance(spec, Vec):
        n = spec.n
        items = {"type": "array", "items": {"type": "number"},
                 "minItems": n or 2, "maxItems": n or 3,
                 "description": f"({spec.axes or ('x, z' if n == 2 else 'x, z in 2D; x, y, z in 3D')})"}
        if spec.default is None:
            return {"anyOf": [items, {"type": "null"}], "default": None}
        return items
    assert isinstance(spec, F), (path, spec)
    out = {"type": TYPES[spec.typ]}
    if spec.choices:
        out = {"enum": list(spec.choices)}
    if spec.typ in (int, float):
        if spec.lo is not None:
            out["exclusiveMinimum" if spec.lo_open else "minimum"] = spec.lo
        if spec.hi is not None:
            out["maximum"] = spec.hi
    if spec.pattern is not None:
        out["pattern"] = f"^{spec.pattern.pattern}$"
    out["description"] = spec.allowed()
    if spec.nullable:  # null as one more value, so that a bad value is reported by its own keyword
        if "enum" in out:
            out["enum"] = out["enum"] + [None]
        else:
            out["type"] = [out["type"], "null"]
        if not out["description"].endswith(" or null"):
            out["description"] += " or null"
        key = tuple(path.split("."))
        if key in NULL_MEANS:
            out["description"] += f" ({NULL_MEANS[key]})"
        elif key in PROFILED:
            out["description"] += " (null: the value of physics.profile)"
    if spec.default is not REQUIRED:
        out["default"] = spec.default
    return out


def text():
    return json.dumps(json_schema(), indent=2) + "\n"


def add_arguments(p):
    p.add_argument("--write", action="store_true", help=f"write it to {PATH.name} in the package (else: stdout)")


def main(args):
    if args.write:
        PATH.write_text(text())
        print(f"wrote {PATH}")
    else:
        print(text(), end="")
    return 0
