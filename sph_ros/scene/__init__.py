"""Scene files: schema, validation, loading, the typed model and the particle geometry they describe."""
from .errors import SceneError
from .loader import load_scene
from .model import Scene

__all__ = ["Scene", "SceneError", "load_scene"]
