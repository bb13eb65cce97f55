"""The output folder of a run: claimed under a lock (one run at a time), refused when it already holds
a run unless overwriting is asked for, and cleared of the previous run's files when it is, so that no
old file sits beside a new summary.

A folder "holds a run" when any file a run writes is there (RUN_FILES, and the node's reset_<n>/
episodes). Overwriting removes those and nothing else: a folder the user keeps other files in keeps them.
The lock is an flock on `.sph-ros.lock` inside the folder, held until the run has closed its outputs
and written summary.json; it holds the pid of its owner.
"""
import fcntl
import os
import re
import shutil
from pathlib import Path

LOCK = ".sph-ros.lock"
RUN_FILES = ("summary.json", "summary.json.tmp", "log", "recording.rrd", "blueprint.rbl", "measurements.csv",
             "track.csv", "force_profiles.csv", ".summary.reserve")
RUN_DIRS = re.compile(r"reset_\d+")  # the node's episodes after /sph/reset
RUNS = Path("runs")


class OutputError(OSError):
    """The output folder cannot be used: a file, not writable, in use by another run, or holding a run."""


def folder_name(name, fallback="scene"):
    """A safe folder name from free text (a scene's name): ASCII letters, digits, '.', '_' and '-'
    only, no leading dot, at most 64 characters; `fallback` when nothing is left."""
    out = re.sub(r"[^A-Za-z0-9._-]+", "_", str(name)).strip("._-")[:64].strip("._-")
    return out or fallback


def default_out(scene_name, root=RUNS):
    """runs/<sanitised scene name>: always a direct child of runs/, whatever the name holds."""
    path = Path(root) / folder_name(scene_name)
    assert path.parent == Path(root)
    return path


class OutputFolder:
    def __init__(self, path, overwrite=False):
        self.path = Path(path)
        self.overwrite = overwrite
        self._fd = None

    def claim(self):
        """Create the folder if need be, take its lock, refuse or clear a previous run. Raises
        OutputError (nothing of the previous run touched) when the folder cannot be used."""
        p = self.path
        if p.exists() and not p.is_dir():
            raise OutputError(f"output folder {p} is a file, not a folder; choose another --out")
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise OutputError(f"cannot create the output folder {p}: {e.strerror or e}") from None
        self._lock()
        try:
            used = self.previous_run()
            if used and not self.overwrite:
                raise OutputError(f"output folder {p} already holds a run ({', '.join(used)}); pass --overwrite to "
                                  "replace it, or choose another --out")
            for name in used:
                target = p / name
                if target.is_dir() and not target.is_symlink():
                    shutil.rmtree(target)
                else:
                    target.unlink(missing_ok=True)
        except OutputError:
            self.release()
            raise
        except OSError as e:
            self.release()
            raise OutputError(f"cannot clear the previous run in {p}: {e.strerror or e}") from None
        return self

    def previous_run(self):
        """Names of the files and folders of a run found in the folder (sorted)."""
        try:
            names = os.listdir(self.path)
        except OSError:
            return []
        return sorted(n for n in names if (n in RUN_FILES or RUN_DIRS.fullmatch(n)) and self._ours(n))

    def _ours(self, name):
        """A `log` folder is a run's when it holds a rosbag2 log (or nothing): another program's log/
        in a folder given as --out is neither refused nor removed."""
        if name != "log":
            return True
        try:
            inside = os.listdir(self.path / name)
        except NotADirectoryError:
            return False
        except OSError:
            return True
        return not inside or any(n == "metadata.yaml" or n.endswith(".mcap") or n == ".recover" for n in inside)

    def _lock(self):
        path = self.path / LOCK
        while True:
            try:
                fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as e:
                raise OutputError(f"cannot write in the output folder {self.path}: {e.strerror or e}") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                owner = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
                os.close(fd)
                raise OutputError(f"output folder {self.path} is in use by another run (pid {owner}); wait for it "
                                  "to end or choose another --out") from None
            try:  # the file may have been removed by its last owner between our open and our lock
                same = os.stat(path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        except OSError as e:
            os.close(fd)
            raise OutputError(f"cannot write in the output folder {self.path}: {e.strerror or e}") from None
        self._fd = fd

    @property
    def held(self):
        return self._fd is not None

    def release(self):
        """Drop the lock (and its file, while still holding it). Idempotent."""
        if self._fd is None:
            return
        try:
            os.unlink(self.path / LOCK)
        except OSError:
            pass
        os.close(self._fd)
        self._fd = None
