"""`sph-ros recover FOLDER`: rewrite a log cut off by a hard kill (SIGKILL, power loss) as a valid
rosbag2 folder, keeping every message up to its last complete chunk; in a damaged log (a flipped
byte), every chunk before the first one that cannot be read (it says where and why it stopped).
FOLDER is the log folder or the run folder holding it as log/."""
import sys

from ..io.mcap_log import recover
from .replay import log_folder


def add_arguments(p):
    p.add_argument("folder", help="log folder (metadata.yaml + .mcap) or a run folder containing log/")


def main(args):
    try:
        folder = log_folder(args.folder)
        count = recover(folder)
    except (FileNotFoundError, ValueError) as e:
        print(f"sph-ros recover: {e}", file=sys.stderr)
        return 2
    print(f"{folder}: {count} messages kept ({count.describe()}); metadata.yaml rewritten")
    return 0
