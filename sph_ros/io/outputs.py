"""Everything a run writes, behind one interface used by the headless run and the node:
the rosbag2/MCAP log of every logged topic, the Rerun mirror, and a CSV of the measurements. Which
topic is logged and how it is mirrored comes from the topic registry (sph_ros.io.topics)."""
import csv
import os
import socket
import time

from .mcap_log import Rosbag2Log


RERUN_PORT = 9876  # RerunLog's default server port
FLUSH_EVERY_S = 5.0  # wall seconds between checks that the recording's writer is still alive


class Outputs:
    """The run's files. `required` names the files the scene asks for ("log", "recording.rrd",
    "measurements.csv"): a failure of one of them fails the run (an OSError from the call that found
    it). A live Rerun stream (connect/serve) that fails only goes in `errors` as a warning. close()
    never raises: it returns [(what, error)] for the outputs it could not close."""

    def __init__(self, scene, out_dir, topics, rerun_path=None, rerun_connect=None, rerun_serve=False):
        """topics: the scene's sph_ros.io.topics.SceneTopics."""
        self.scene = scene
        self.out_dir = out_dir
        self.topics = topics
        o = scene.output
        self.log = None
        self.rerun = None
        self._csv_file = None
        self._csv = None
        self._columns = None
        self.required = set()
        self.errors = []  # (what, message) noted during the run
        self._rerun_file = bool(o.rerun)
        self._rerun_live = bool(rerun_connect or rerun_serve)
        self._next_flush = time.monotonic() + FLUSH_EVERY_S
        try:
            if o.mcap:
                self.required.add("log")
                # log time = the wall-clock time the run started + simulated time: tools show the date
                self.log = Rosbag2Log(out_dir / "log", time_origin_ns=time.time_ns())
                for name, topic in topics.logged():
                    self.log.add_topic(name, topic.type, topic.qos_profile)
            self.required.add("measurements.csv")
            self._csv_file = open(out_dir / "measurements.csv", "w", newline="")
            if o.rerun or rerun_connect or rerun_serve:
                path = rerun_path or (out_dir / "recording.rrd" if o.rerun else None)
                if o.rerun:
                    self.required.add("recording.rrd")
                self.rerun = _rerun_log(path, rerun_connect, rerun_serve, f"sph_ros_{scene.name}")
        except BaseException:
            self.close()
            raise

    def write(self, name, t, cdr, content):
        """Log one message already serialised on its (resolved) topic, and mirror what it carries
        (`content`, see io.topics.Topic) to Rerun."""
        topic, instance = self.topics.by_name[name]
        if self.log and topic.logged:
            self.log.write(name, t, cdr)
        if self.rerun is not None and topic.mirror:
            self._rr(topic.mirror, t, content, instance)

    def _rr(self, mirror, *args):
        """`mirror(rerun, *args)` on the Rerun stream; every FLUSH_EVERY_S also a flush of a file-only
        recording (a live stream is never waited for), which is where a dead file writer (a full disk)
        shows: the recording's failure ends the run, a live stream's is noted."""
        if self.rerun is None:
            return
        try:
            mirror(self.rerun, *args)
            if not self._rerun_live and time.monotonic() >= self._next_flush:
                self._next_flush = time.monotonic() + FLUSH_EVERY_S
                self.rerun.rec.flush()
        except Exception as e:  # noqa: BLE001 (rerun raises RuntimeError for I/O)
            self._rerun_failed(e)

    def _rerun_failed(self, e):
        rerun, self.rerun = self.rerun, None
        try:
            rerun.close()
        except Exception:  # noqa: BLE001 (it failed already)
            pass
        why = f"{e}{self._disk_note()}"
        if self._rerun_part(e) == "recording.rrd":
            raise OSError(f"writing recording.rrd: {why}") from e
        self.errors.append(("rerun stream", why))

    def _rerun_part(self, e):
        """Which part of the Rerun output an error is about: the file, or the live stream (one stream
        feeds both; rerun's file writer names itself, a connection or a server names its URI)."""
        if not self._rerun_file:
            return "rerun stream"
        if not self._rerun_live:
            return "recording.rrd"
        text = str(e).lower()
        return "recording.rrd" if any(w in text for w in ("file", "space", "os error", "disk")) else "rerun stream"

    def _disk_note(self):
        try:
            st = os.statvfs(self.out_dir)
        except OSError:
            return ""
        free = st.f_bavail * st.f_frsize
        return f" (the disk is full: {free} bytes free in {self.out_dir})" if free < (1 << 20) else ""

    def sample(self, rec):
        """One row of measurements.csv (the first record's columns: a record of other columns is refused)."""
        row = flatten(rec)
        if self._csv is None:
            self._columns = list(row)
            self._csv = csv.writer(self._csv_file)
            self._csv.writerow(self._columns)
        elif list(row) != self._columns:
            raise ValueError(f"a record with other columns than measurements.csv's: {sorted(row)}")
        self._csv.writerow(row.values())

    def close(self):
        """Close every file (each on its own: one failing does not keep the others open); safe to call
        twice. Returns [(what, error)] for those that failed to close."""
        failed = []
        if self.log:
            try:
                self.log.close()
            except Exception as e:  # noqa: BLE001 (e.g. the disk is full)
                failed.append(("log", str(e)))
        if self.rerun:
            rerun, self.rerun = self.rerun, None
            try:
                rerun.close()
                if getattr(rerun, "reusable", False):
                    _STREAMS[rerun.app_id] = rerun.rec  # the next run of this process takes it
            except Exception as e:  # noqa: BLE001 (rerun raises RuntimeError for I/O)
                failed.append((self._rerun_part(e), f"{e}{self._disk_note()}"))
        if self._csv_file is not None and not self._csv_file.closed:
            try:
                self._csv_file.close()
            except OSError as e:
                failed.append(("measurements.csv", str(e)))
        return failed


# Rerun streams kept for reuse, by application id. rerun-sdk does not give back what a recording stream
# took when it is closed and dropped (0.5 MB a stream, 1.2 MB with its blueprint, measured with 0.41): a
# node reset every few seconds would grow without bound. A file-only recording (no viewer connection,
# no server) therefore reuses the stream of the previous run of the same scene in this process, with a
# new file sink; the first file carries the blueprint, later ones have it beside them (blueprint.rbl,
# open both in the viewer). The files of one process's runs share the stream's recording id.
_STREAMS = {}
_BLUEPRINTS = {}  # application id -> the blueprint as .rbl bytes
_SERVED = set()  # ports a Rerun server of this process has bound (an earlier episode's may linger)


def _rerun_log(path, connect, serve, app_id):
    from .rerun_log import RerunLog  # imported only when a recording is asked for

    if path is None or connect or serve:
        log = RerunLog(path=path, connect=connect, serve=serve, port=RERUN_PORT, app_id=app_id)
        if serve:
            _SERVED.add(RERUN_PORT)
        return log
    rec = _STREAMS.pop(app_id, None)
    if rec is None:
        log = RerunLog(path=path, app_id=app_id)
    else:
        log = RerunLog.to_file(rec, path)
        with open(os.path.join(os.path.dirname(os.fspath(path)), "blueprint.rbl"), "wb") as f:
            f.write(_blueprint_bytes(app_id))
    log.reusable, log.app_id = True, app_id
    return log


def _blueprint_bytes(app_id):
    if app_id not in _BLUEPRINTS:
        from rerun.blueprint.api import create_in_memory_blueprint

        from .blueprint import blueprint
        from .topics import SERIES_ROOTS

        _BLUEPRINTS[app_id] = create_in_memory_blueprint(application_id=app_id,
                                                         blueprint=blueprint(SERIES_ROOTS)).drain_as_bytes()
    return _BLUEPRINTS[app_id]


def check_port_free(port, host="127.0.0.1"):
    """Raise OutputError when host:port is taken (a Rerun server would fail only in its own thread,
    after the run had started). A port this process served before (the previous episode of a node
    that was reset) is not checked: its server is the one going away."""
    from ..outdir import OutputError

    if port in _SERVED:
        return

    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # a port in TIME_WAIT is free
        s.bind((host, port))
    except OSError as e:
        raise OutputError(f"rerun_serve: port {port} on {host} is in use ({e.strerror or e}); stop what holds "
                          "it (another run's viewer server?) or run without rerun_serve") from None
    finally:
        s.close()


def flatten(rec):
    """One CSV row of a measurement record."""
    row = {"t": rec["t"]}
    for name, (_, _, eta) in rec["gauges"].items():
        row[f"gauge.{name}.eta"] = eta
    for name, v in rec["probes"].items():
        for axis, c in zip("xyz", v):
            row[f"probe.{name}.v{axis}"] = float(c)
    for name, p in rec["pressure_probes"].items():
        row[f"pressure.{name}"] = p
    for name, (force, moment) in rec["structures"].items():
        for axis, c in zip("xyz", force):
            row[f"structure.{name}.F{axis}"] = float(c)
        for axis, c in zip("xyz", moment):
            row[f"structure.{name}.M{axis}"] = float(c)
    for name, (force, _) in rec.get("structures_fluid_side", {}).items():  # the second estimate
        for axis, c in zip("xyz", force):
            row[f"structure.{name}.F{axis}_fluid_side"] = float(c)
    for name, (x, u, f) in rec["wavemakers"].items():
        row[f"wavemaker.{name}.x"], row[f"wavemaker.{name}.u"], row[f"wavemaker.{name}.force"] = x, u, f
    return row
