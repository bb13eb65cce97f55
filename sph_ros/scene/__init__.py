"""Scene files: schema, validation, loading and the particle geometry they describe."""
from .errors import SceneError
from .loader import load_scene

__all__ = ["SceneError", "load_scene"]
