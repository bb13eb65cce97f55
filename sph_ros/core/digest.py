"""A digest of the core's numerics sources, captured by the compiled closures (pair loops, mDBC, point
sums). Numba's disk cache keys a closure on the values it captures, but it checks only the closure's
own source file for changes, not the inlined functions it calls from other modules (core/terms.py,
core/kernel.py): with the digest among the captured values, any change to those sources (an edit,
an upgrade of the package) gives new cache entries instead of stale compiled code."""
import hashlib
from pathlib import Path

_HERE = Path(__file__).resolve().parent
_SOURCES = sorted(_HERE.glob("*.py")) + [_HERE.parent / "measure" / "kernel_sums.py"]
SOURCES_DIGEST = int(hashlib.sha256(b"".join(p.read_bytes() for p in _SOURCES)).hexdigest()[:12], 16)
