"""Declarative schema of a scene file, and the validator that applies it (types, ranges, defaults).

A field is `F(type, default, lo, hi, ...)`; a section is a dict of fields; `ListOf(section)` a list
of sections; `Vec()` a list of floats of the scene's dimension (x, z in 2D; x, y, z in 3D).
"""
import math
import re

from ..core.mdbc import INTERPOLATION, VELOCITY
from ..core.stepping import INTEGRATORS
from .profiles import PROFILE_NAMES

REQUIRED = object()
_FLOAT = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


class F:
    def __init__(self, typ, default=REQUIRED, lo=None, hi=None, lo_open=False, choices=None, nullable=False,
                 pattern=None, pattern_help=None):
        self.typ, self.default, self.lo, self.hi = typ, default, lo, hi
        self.lo_open, self.choices, self.nullable = lo_open, choices, nullable
        self.pattern, self.pattern_help = pattern, pattern_help  # a str field's grammar (re.fullmatch)

    def allowed(self):
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.pattern_help:
            return self.pattern_help
        lo = "-inf" if self.lo is None else f"{self.lo:g}"
        hi = "inf" if self.hi is None else f"{self.hi:g}"
        name = {float: "a number", int: "an integer", bool: "true or false", str: "a string"}[self.typ]
        if self.typ in (float, int) and (self.lo is not None or self.hi is not None):
            return f"{name} in {'(' if self.lo_open else '['}{lo}, {hi}]" + (" or null" if self.nullable else "")
        return name + (" or null" if self.nullable else "")


class Vec:
    """A point or extent in the scene's dimension; `n` fixes the length (2 for a 2D-only field), `axes`
    names its components when they are not the scene's (x, z in 2D; x, y, z in 3D)."""

    def __init__(self, default=REQUIRED, n=None, axes=None):
        self.default, self.n, self.axes = default, n, axes

    def axes_for(self, dim):
        return self.axes or ("x, z" if (self.n or dim) == 2 else "x, y, z")


MAX_ITEMS = 1000  # entries of any list: a check may compare them pairwise, and each costs every sample


class ListOf:
    def __init__(self, item, min_len=0, default=None, max_len=MAX_ITEMS):
        self.item, self.min_len, self.max_len = item, min_len, max_len
        self.default = [] if default is None else default


class OneOf:
    """A section chosen by its `kind` field (`default_kind` when the field is left out)."""

    def __init__(self, variants, default=REQUIRED, default_kind=None):
        self.variants, self.default, self.default_kind = variants, default, default_kind


POS = dict(lo=0.0, lo_open=True)
SEGMENT = {"period": F(float, **POS, hi=100.0), "stroke": F(float, lo=0.0, hi=100.0), "cycles": F(float, **POS)}
SCRIPTS = {
    "none": {},
    "sine": {"stroke": F(float, lo=0.0, hi=100.0), "period": F(float, **POS, hi=100.0), "ramp": F(float, 1.0, lo=0.0)},
    "segments": {"segments": ListOf(SEGMENT, min_len=1), "blend": F(float, 0.25, **POS, hi=100.0)},
    "solitary": {"height": F(float, **POS, hi=100.0), "delay": F(float, 0.0, lo=0.0)},
}
WALLS = ("bottom", "left", "right", "front", "back")  # front/back (y faces) exist in 3D only
# Gauge, probe, structure and wavemaker names become ROS topic names (/sph/gauges/<name>, ...): the ROS 2
# grammar (ASCII letters, digits and _, not starting with a digit), without a leading _ (a hidden topic).
NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,63}")
NAME_HELP = ("use letters, digits and _ (ASCII, starting with a letter, at most 64 characters): "
             "it names a ROS topic")


def TopicName():  # noqa: N802 (a field constructor, like F)
    return F(str, pattern=NAME, pattern_help=NAME_HELP)


NAMED_POINT = {"name": TopicName(), "point": Vec()}
STRUCTURE = {  # the fields every kind of structure has
    "name": TopicName(),
    "hollow": F(bool, True),
    "dx": F(float, None, lo=0.0, lo_open=True, hi=10.0, nullable=True),
    "reference_point": Vec(None),
    "density_relaxation": F(bool, False),
}
STRUCTURES = {
    "box": {**STRUCTURE, "min": Vec(), "max": Vec()},
    # a vertical circular cylinder (a pile, a column): axis through `center` (x, y), from z = bottom to top
    "cylinder": {**STRUCTURE, "center": Vec(n=2, axes="x, y"), "radius": F(float, lo=0.0, lo_open=True, hi=1e3),
                 "bottom": F(float), "top": F(float)},
}

SCHEMA = {
    "name": F(str),
    "description": F(str, ""),
    "dimensions": F(int, choices=(2, 3)),
    "domain": {"min": Vec(None), "max": Vec(None)},
    "resolution": {
        "dx": F(float, lo=0.0, lo_open=True, hi=10.0),
        "h_over_dx": F(float, None, lo=0.5, hi=3.0, nullable=True),  # null: the profile's
        "boundary_dx": F(float, None, lo=0.0, lo_open=True, hi=10.0, nullable=True),
        "boundary_h_over_dx": F(float, None, lo=0.5, hi=3.0, nullable=True),
        "boundary_layers": F(int, 2, lo=1, hi=4),
        "lattice": F(str, "cartesian", choices=("cartesian", "staggered")),
        "kernel": F(str, None, choices=("cubic_spline", "wendland_c2"), nullable=True),  # null: the profile's
        "gradient": F(str, None, choices=("kernel", "lattice"), nullable=True),  # null: the profile's
    },
    "physics": {
        "rho0": F(float, 1000.0, lo=1.0, hi=1e5),
        "gravity": F(float, 9.81, lo=0.0, hi=1000.0),
        "c0": F(float, None, lo=0.0, lo_open=True, hi=1e5, nullable=True),
        "c0_factor": F(float, 10.0, lo=1.0, hi=1000.0),
        "reference_depth": F(float, None, lo=0.0, lo_open=True, nullable=True),
        "gamma": F(float, 7.0, lo=1.0, hi=10.0),
        "alpha": F(float, 0.01, lo=0.0, hi=2.0),
        "xsph_eps": F(float, None, lo=0.0, hi=1.0, nullable=True),  # null: the profile's
        "density": F(str, "continuity", choices=("continuity", "summation")),
        "mass": F(str, None, choices=("uniform", "hydrostatic"), nullable=True),  # null: the profile's
        "tensile_correction": F(bool, False),
        "density_diffusion": F(float, None, lo=0.0, hi=1.0, nullable=True),  # null: the profile's
        "diffusion_variant": F(str, None, choices=("molteni", "fourtakas"), nullable=True),  # null: the profile's
        "profile": F(str, "seed", choices=PROFILE_NAMES),  # scene/profiles.py: defaults of the null fields
    },
    "time": {
        "t_end": F(float, lo=0.0, lo_open=True, hi=1e6),
        "dt": F(float, None, lo=0.0, lo_open=True, hi=10.0, nullable=True),
        "cfl": F(float, None, lo=0.0, lo_open=True, hi=1.0, nullable=True),  # null: the profile's
        "integrator": F(str, None, choices=tuple(INTEGRATORS), nullable=True),  # null: the profile's
        "verlet_steps": F(int, 40, lo=2, hi=10000),
        "allow_unstable_dt": F(bool, False),
    },
    "boundary": {
        "method": F(str, None, choices=("dbc", "mdbc"), nullable=True),  # null: the profile's
        "velocity": F(str, "wall", choices=VELOCITY),  # mdbc: the wall's, or extrapolated no-slip / free-slip
        "layout": F(str, None, choices=("staggered", "lattice"), nullable=True),  # walls' rows; null: the profile's
        # mdbc: the ghost's value corrected to first order, or its Shepard value carried hydrostatically; null:
        # first_order with density diffusion, shepard without (scene/profiles.py apply_profile)
        "interpolation": F(str, None, choices=INTERPOLATION, nullable=True),
        "density_floor": F(bool, None, nullable=True),  # boundary densities >= rho0; null: the profile's
    },
    "tank": {"min": Vec(None), "max": Vec(None), "walls": ListOf(F(str, choices=WALLS), default=list(WALLS))},
    "fluid": ListOf({"min": Vec(), "max": Vec()}, min_len=1),
    "slopes": ListOf({"start": Vec(n=2), "end": Vec(n=2)}),
    "structures": ListOf(OneOf(STRUCTURES, default_kind="box")),
    "wavemakers": ListOf({
        "name": TopicName(),
        "x": F(float),
        "script": OneOf(SCRIPTS, default={"kind": "none"}),
        "limits": {"stroke": F(float, **POS, hi=100.0), "velocity": F(float, 2.0, **POS, hi=100.0),
                   "acceleration": F(float, 20.0, **POS, hi=1e4)},
        "command": {"timeout": F(float, 1.0, **POS), "fallback": F(str, "hold", choices=("hold", "script"))},
    }),
    "measurements": {
        "gauges": ListOf({"name": TopicName(), "x": F(float), "y": F(float, 0.0)}),
        "probes": ListOf(NAMED_POINT),
        "pressure_probes": ListOf(NAMED_POINT),
    },
    "output": {
        "sample_every": F(float, 0.01, lo=1e-9, hi=1e6),  # the log stamps whole nanoseconds
        "particles_every": F(float, 0.05, lo=1e-9, hi=1e6),
        "include_boundary": F(bool, False),
        "mcap": F(bool, True),
        "rerun": F(bool, True),
    },
    "guards": {"density_band": ListOf(F(float, lo=0.0, hi=100.0), default=[0.5, 2.0]),
               "max_penetrations": F(int, None, lo=0, nullable=True)},  # null: count boundary crossings only
}


def validate(doc, spec, path, dim, problems):
    """Return doc with defaults filled in; append (path, message) for each problem found."""
    if isinstance(spec, dict):
        return _section(doc, spec, path, dim, problems)
    if isinstance(spec, ListOf):
        return _list(doc, spec, path, dim, problems)
    if isinstance(spec, OneOf):
        return _one_of(doc, spec, path, dim, problems)
    if isinstance(spec, Vec):
        return _vec(doc, spec, path, dim, problems)
    return _scalar(doc, spec, path, problems)


def _join(path, key):
    return f"{path}.{key}" if path else str(key)


def _section(doc, spec, path, dim, problems):
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        problems.append((path, f"expected a mapping of {sorted(spec)}, got {type(doc).__name__} {doc!r}"))
        return None
    for key in doc:
        if key not in spec:
            problems.append((_join(path, key), f"unknown field (allowed: {', '.join(spec)})"))
    out = {}
    for key, sub in spec.items():
        p = _join(path, key)
        if key not in doc:
            default = getattr(sub, "default", None) if not isinstance(sub, dict) else {}
            if default is REQUIRED:
                problems.append((p, "missing required field" + (f" ({sub.allowed()})" if isinstance(sub, F) else "")))
                continue
            if not isinstance(sub, (dict, ListOf, OneOf)):
                out[key] = default
                continue
            out[key] = validate(default, sub, p, dim, problems)
            continue
        out[key] = validate(doc[key], sub, p, dim, problems)
    return out


def _list(doc, spec, path, dim, problems):
    if not isinstance(doc, list):
        problems.append((path, f"expected a list, got {type(doc).__name__} {doc!r}"))
        return []
    if len(doc) < spec.min_len:
        problems.append((path, f"needs at least {spec.min_len} entries, got {len(doc)}"))
    if len(doc) > spec.max_len:
        problems.append((path, f"has {len(doc)} entries; at most {spec.max_len}"))
        return []
    return [validate(item, spec.item, f"{path}[{i}]", dim, problems) for i, item in enumerate(doc)]


def _one_of(doc, spec, path, dim, problems):
    if isinstance(doc, dict) and "kind" not in doc and spec.default_kind:
        doc = {**doc, "kind": spec.default_kind}
    if not isinstance(doc, dict) or "kind" not in doc:
        problems.append((_join(path, "kind"), f"missing; one of {', '.join(spec.variants)}"))
        return None
    kind = doc["kind"]
    if not isinstance(kind, str) or kind not in spec.variants:
        problems.append((_join(path, "kind"), f"{_short(kind)} is not allowed; one of {', '.join(spec.variants)}"))
        return None
    out = _section({k: v for k, v in doc.items() if k != "kind"}, spec.variants[kind], path, dim, problems)
    return None if out is None else {"kind": kind, **out}


def _vec(doc, spec, path, dim, problems):
    n = spec.n or dim
    if doc is None and spec.default is None:
        return None
    if not isinstance(doc, (list, tuple)) or len(doc) != n:
        problems.append((path, f"expected a list of {n} numbers ({spec.axes_for(dim)}), got {_short(doc)}"))
        return None
    out = []
    for i, v in enumerate(doc):
        x = number(v)
        if x is None or not math.isfinite(x):
            problems.append((f"{path}[{i}]", f"expected a finite number, got {_short(v)}"))
            return None
        out.append(x)
    return out


def number(v):
    """v as a float if it is a number: an int or float (not a bool), or a string that reads as one
    (PyYAML, a YAML 1.1 reader, gives 1e-5 as a string where YAML 1.2 reads a number); else None.
    The one rule for every number field, alone or in a list."""
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        try:
            return float(v)
        except OverflowError:  # an int beyond the float range
            return math.inf if v > 0 else -math.inf
    if isinstance(v, str) and len(v) < 64:
        text = v.strip(" \t\r\n")  # YAML's own blanks only: str.strip() also takes '\x1f', which float() refuses
        if _FLOAT.fullmatch(text):
            return float(text)
    return None


def _short(v, n=60):
    """repr of v, cut to n characters (a bad value may be a whole document)."""
    try:
        r = repr(v)
    except ValueError:  # an int too long to convert
        return f"a {type(v).__name__} too long to show"
    return r if len(r) <= n else r[:n - 4] + " ..."


def _scalar(doc, spec, path, problems):
    if doc is None and spec.nullable:
        return None
    typ = spec.typ
    ok = isinstance(doc, typ) and not (typ is not bool and isinstance(doc, bool))
    if typ is float and number(doc) is not None:
        doc, ok = number(doc), True
    if not ok:
        problems.append((path, f"got {type(doc).__name__} {_short(doc)}; expected {spec.allowed()}"))
        return None
    if spec.choices and doc not in spec.choices:
        problems.append((path, f"{_short(doc)} is not allowed; expected {spec.allowed()}"))
        return None
    if spec.pattern is not None and not spec.pattern.fullmatch(doc):
        problems.append((path, f"{_short(doc)}: {spec.pattern_help}"))
        return None
    if typ in (int, float):
        below = spec.lo is not None and (doc < spec.lo or (spec.lo_open and doc == spec.lo))
        if (typ is float and not math.isfinite(doc)) or below or (spec.hi is not None and doc > spec.hi):
            problems.append((path, f"{_short(doc)} is out of range; expected {spec.allowed()}"))
            return None
    return doc
