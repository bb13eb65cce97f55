"""Where the shipped scenes are: the source tree's config/ when the package runs from a checkout,
else the share/sph_ros/config that a wheel (pip) or colcon install puts under its prefix."""
import sys
from pathlib import Path

DEFAULT_SCENE = "wave_flume_deck_2d.yaml"
_HERE = Path(__file__).resolve()
_TREE = _HERE.parents[1] / "config"
# <prefix>/lib/pythonX.Y/site-packages/sph_ros/paths.py -> <prefix>/share/sph_ros/config
_PREFIX = _HERE.parents[4] / "share" / "sph_ros" / "config" if len(_HERE.parents) > 4 else None


def config_dir():
    """The folder holding the shipped scenes (config/ with seed/, stability/, sweeps/)."""
    places = [_TREE] + ([_PREFIX] if _PREFIX else []) + [Path(sys.prefix) / "share" / "sph_ros" / "config"]
    try:
        from ament_index_python.packages import get_package_share_directory
        places.append(Path(get_package_share_directory("sph_ros")) / "config")
    except (ImportError, LookupError, OSError, ValueError):
        pass
    for place in places:
        if (place / DEFAULT_SCENE).is_file():
            return place
    raise FileNotFoundError("the shipped scenes are in none of " + ", ".join(str(p) for p in places)
                            + "; reinstall sph_ros (its wheel puts them under share/sph_ros/config)")


def default_scene():
    """The default scene, config/wave_flume_deck_2d.yaml."""
    return config_dir() / DEFAULT_SCENE
