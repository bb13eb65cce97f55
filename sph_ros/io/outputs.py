"""Everything a run writes, behind one interface used by the headless run and the node:
the rosbag2/MCAP log of every logged topic, the Rerun mirror, and a CSV of the measurements. Which
topic is logged and how it is mirrored comes from the topic registry (sph_ros.io.topics)."""
import csv
import time

from . import messages as msg
from .mcap_log import Rosbag2Log


class Outputs:
    def __init__(self, scene, out_dir, topics, rerun_path=None, rerun_connect=None, rerun_serve=False):
        """topics: the scene's sph_ros.io.topics.SceneTopics."""
        self.scene = scene
        self.out_dir = out_dir
        self.topics = topics
        o = scene["output"]
        self.log = None
        self.rerun = None
        if o["mcap"]:
            # log time = the wall-clock time the run started + simulated time: tools show the date
            self.log = Rosbag2Log(out_dir / "log", time_origin_ns=time.time_ns())
            for name, topic in topics.logged():
                self.log.add_topic(name, topic.type, topic.qos_profile)
        if o["rerun"] or rerun_connect or rerun_serve:
            from .rerun_log import RerunLog  # imported only when a recording is asked for
            self.rerun = RerunLog(path=rerun_path or (out_dir / "recording.rrd" if o["rerun"] else None),
                                  connect=rerun_connect, serve=rerun_serve, app_id=f"sph_ros_{scene['name']}")
        self._csv_file = open(out_dir / "measurements.csv", "w", newline="")
        self._csv = None

    def write(self, name, t, cdr):
        """Log one message already serialised on its (resolved) topic, and mirror it to Rerun."""
        topic, instance = self.topics.by_name[name]
        if self.log and topic.logged:
            self.log.write(name, t, cdr)
        if self.rerun and topic.mirror:
            topic.mirror(self.rerun, t, msg.decode(topic.type, cdr), instance)

    def sample(self, rec):
        """One row of measurements.csv."""
        row = flatten(rec)
        if self._csv is None:
            self._csv = csv.DictWriter(self._csv_file, fieldnames=list(row))
            self._csv.writeheader()
        self._csv.writerow(row)

    def close(self):
        """Close every file; safe to call twice, and on the way out of a failed run."""
        if self.log:
            self.log.close()
        if self.rerun:
            self.rerun.close()
        if not self._csv_file.closed:
            self._csv_file.close()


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
    for name, (force, _) in rec.get("structures_fluid_side", {}).items():  # mDBC: the second estimate
        for axis, c in zip("xyz", force):
            row[f"structure.{name}.F{axis}_fluid_side"] = float(c)
    for name, (x, u, f) in rec["wavemakers"].items():
        row[f"wavemaker.{name}.x"], row[f"wavemaker.{name}.u"], row[f"wavemaker.{name}.force"] = x, u, f
    return row
