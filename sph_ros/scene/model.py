"""The typed scene model, generated from the schema (scene/schema.py's SCHEMA, the one source of the
fields): a class per section, with a typed attribute per field, so a new field in SCHEMA is a new
attribute here with no other change.

    scene = load_scene("config/dam_break_2d.yaml")
    scene.resolution.dx, scene.fluid[0].max, scene.structures[0].bbox()

Every object is also readable the old way, as a read-only mapping (`scene["physics"]["alpha"]`,
`"dx" in scene["resolution"]`, `dict(scene["time"])`), so code written for the validated dict keeps
working. `to_dict()` gives plain dicts and lists back (JSON-ready). A section chosen by its `kind`
(`OneOf`: wavemaker scripts, structures) is one class per kind; structures also carry their kind's
geometry (scene/structures.py).
"""
import dataclasses
import typing
from collections.abc import Mapping

from .schema import SCHEMA, F, ListOf, OneOf, Vec
from .structures import GEOMETRY

#: Python class names for sections whose path would make a poor one.
NAMES = {"": "Scene", "fluid[]": "FluidBlock", "slopes[]": "Slope", "structures[]": "Structure",
         "wavemakers[]": "Wavemaker", "wavemakers[].limits": "PistonLimits", "wavemakers[].command": "PistonCommand",
         "wavemakers[].script": "Script", "wavemakers[].script.segments[]": "Segment",
         "measurements.gauges[]": "Gauge", "measurements.probes[]": "Probe",
         "measurements.pressure_probes[]": "PressureProbe"}
#: Behaviour mixed into the class of a OneOf variant: (path, kind) -> class.
MIXINS = {("structures[]", kind): cls for kind, cls in GEOMETRY.items()}


class Section(Mapping):
    """Base of every generated class: typed attributes, readable as a mapping of its fields."""

    _fields: typing.ClassVar[tuple] = ()
    _derived: typing.ClassVar[tuple] = ()  # properties also readable as s[name] (not fields)

    def __getitem__(self, key):
        if isinstance(key, str) and (key in self._fields or key in self._derived):
            return getattr(self, key)
        raise KeyError(key)

    def __setitem__(self, key, value):
        if not (isinstance(key, str) and key in self._fields):
            raise KeyError(f"{type(self).__name__} has no field {key!r}")
        setattr(self, key, value)

    def __iter__(self):
        return iter(self._fields)

    def __len__(self):
        return len(self._fields)

    def to_dict(self):
        """Plain dicts and lists (what the validator returned), e.g. for JSON."""
        return {k: _plain(getattr(self, k)) for k in self._fields}

    def __repr__(self):
        return f"{type(self).__name__}({', '.join(f'{k}={getattr(self, k)!r}' for k in self._fields)})"


def _plain(v):
    if isinstance(v, Section):
        return v.to_dict()
    if isinstance(v, list):
        return [_plain(x) for x in v]
    return v


def _camel(path):
    last = [p for p in path.replace("[]", "").split(".") if p][-1]
    return "".join(w.capitalize() for w in last.split("_"))


CLASSES = {}  # path (and "path:kind" for a OneOf variant) -> generated class


def _annotation(spec, path):
    if isinstance(spec, dict):
        return _section_class(spec, path)
    if isinstance(spec, ListOf):
        return list[_annotation(spec.item, path + "[]")]
    if isinstance(spec, OneOf):
        variants = tuple(_variant_class(spec, path, kind) for kind in spec.variants)
        return typing.Union[variants] if len(variants) > 1 else variants[0]
    if isinstance(spec, Vec):
        return list[float] if spec.default is not None else typing.Optional[list[float]]
    assert isinstance(spec, F), spec
    t = typing.Literal[spec.choices] if spec.choices else spec.typ
    return typing.Optional[t] if spec.nullable or spec.default is None else t


def _make(name, fields, bases, path):
    clash = [f for f, _ in fields if hasattr(Section, f) or any(hasattr(b, f) for b in bases[:-1])]
    if clash:
        raise TypeError(f"scene schema: field(s) {clash} of {path or 'the scene'} clash with the model's methods")
    cls = dataclasses.make_dataclass(name, fields, bases=bases, eq=False, repr=False)
    cls._fields = tuple(f for f, _ in fields)
    cls.__module__ = __name__
    cls.__doc__ = f"Scene section {path or '(top level)'}, generated from SCHEMA."
    globals()[name] = cls
    return cls


def _section_class(spec, path, extra=(), bases=(Section,), name=None):
    fields = [(k, _annotation(sub, f"{path}.{k}" if path else k)) for k, sub in spec.items()] + list(extra)
    cls = _make(name or NAMES.get(path) or _camel(path), fields, bases, path)
    CLASSES[path] = cls
    return cls


def _variant_class(spec, path, kind):
    key = f"{path}:{kind}"
    if key in CLASSES:
        return CLASSES[key]
    base = NAMES.get(path) or _camel(path)
    mixin = MIXINS.get((path, kind))
    name = mixin.__name__.removesuffix("Geometry") if mixin else _camel(kind) + base
    fields = [("kind", typing.Literal[kind])] + [(k, _annotation(sub, f"{path}.{k}"))
                                                   for k, sub in spec.variants[kind].items()]
    cls = _make(name, fields, ((mixin,) if mixin else ()) + (Section,), key)
    CLASSES[key] = cls
    return cls


Scene = _section_class(SCHEMA, "", extra=[("source", str)])


def build_scene(validated, source=None):
    """The typed Scene of a validated scene dict (every field present, as schema.validate returns it)."""
    scene = _build(validated, SCHEMA, "")
    scene.source = source if source is not None else validated.get("source", "<dict>")
    return scene


def _build(value, spec, path):
    if value is None:
        return None
    if isinstance(spec, dict):
        kw = {k: _build(value.get(k), sub, f"{path}.{k}" if path else k) for k, sub in spec.items()}
        if path == "":
            kw["source"] = None
        return CLASSES[path](**kw)
    if isinstance(spec, ListOf):
        return [_build(v, spec.item, path + "[]") for v in value]
    if isinstance(spec, OneOf):
        kind = value["kind"]
        kw = {k: _build(value.get(k), sub, f"{path}.{k}") for k, sub in spec.variants[kind].items()}
        return CLASSES[f"{path}:{kind}"](kind=kind, **kw)
    if isinstance(spec, Vec):
        return list(value)
    return value
