"""Everything a run writes, behind one interface used by the headless run and the node:
the rosbag2/MCAP log of every topic, the Rerun mirror, and a CSV of the measurements."""
import csv

import numpy as np

from . import topics as tp
from .mcap_log import Rosbag2Log


class Outputs:
    def __init__(self, scene, out_dir, rerun_path=None, rerun_connect=None, rerun_serve=False, extra_topics=()):
        self.scene = scene
        self.out_dir = out_dir
        o = scene["output"]
        self.log = None
        self.rerun = None
        if o["mcap"]:
            self.log = Rosbag2Log(out_dir / "log")
            for topic, typ in tp.published_topics(scene) + list(extra_topics):
                self.log.add_topic(topic, typ, tp.QOS.get(topic))
        if o["rerun"] or rerun_connect or rerun_serve:
            from .rerun_log import RerunLog  # imported only when a recording is asked for
            self.rerun = RerunLog(path=rerun_path or (out_dir / "recording.rrd" if o["rerun"] else None),
                                  connect=rerun_connect, serve=rerun_serve, app_id=f"sph_ros_{scene['name']}")
        self._csv_file = open(out_dir / "measurements.csv", "w", newline="")
        self._csv = None

    def write(self, topic, t, cdr):
        """Log one message already serialised (the node calls this for what it publishes)."""
        if self.log:
            self.log.write(topic, t, cdr)

    def sample(self, rec, messages=None):
        """Log a measurement record; `messages` are its CDR messages if the caller already built them."""
        for topic, cdr in messages if messages is not None else tp.record_messages(rec):
            self.write(topic, rec["t"], cdr)
        row = flatten(rec)
        if self._csv is None:
            self._csv = csv.DictWriter(self._csv_file, fieldnames=list(row))
            self._csv.writeheader()
        self._csv.writerow(row)
        if self.rerun:
            t = rec["t"]
            for name, (_, _, eta) in rec["gauges"].items():
                self.rerun.scalar(t, f"gauges/{name}", eta)
            for name, v in rec["probes"].items():
                self.rerun.scalar(t, f"probes/{name}", list(map(float, v)))
            for name, (force, moment) in rec["structures"].items():
                self.rerun.scalar(t, f"forces/{name}/force", force.tolist())
                self.rerun.scalar(t, f"forces/{name}/moment", moment.tolist())
            for name, (x, u, f) in rec["wavemakers"].items():
                self.rerun.scalar(t, f"wavemaker/{name}", [x, u, f])

    def particles(self, t, fields, cdr=None):
        self.write(tp.PARTICLES, t, cdr if cdr is not None else tp.cloud_message(t, fields))
        if self.rerun:
            pos = np.stack([fields["x"], fields["y"], fields["z"]], axis=1)
            speed = np.sqrt(fields["vx"] ** 2 + fields["vy"] ** 2 + fields["vz"] ** 2)
            self.rerun.particles(t, pos, speed, fields["pressure"], fields["kind"])

    def diagnostics(self, t, stats, cdr=None):
        self.write(tp.DIAGNOSTICS, t, cdr if cdr is not None else tp.diagnostics_message(t, stats))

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
    for name, (x, u, f) in rec["wavemakers"].items():
        row[f"wavemaker.{name}.x"], row[f"wavemaker.{name}.u"], row[f"wavemaker.{name}.force"] = x, u, f
    return row
