"""Rerun recording: written headless, read back with RrdReader and the rerun CLI."""

import os
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from sph_ros.io.topics import SERIES_ROOTS
from sph_ros.io.rerun_log import LOG_TIME, SERIES_BATCH, SOLID_RGB, TIMELINE, RerunLog, colormap

RERUN_CLI = Path(sys.executable).with_name("rerun")


def rgba(rgb):
    return (rgb[0] << 24) | (rgb[1] << 16) | (rgb[2] << 8) | 0xFF


def chunks(path, store=None):
    return list(RrdReader(path).stream(store=store))


def test_colormap():
    c = colormap(np.array([0.0, 5.0, 10.0, np.nan]))
    assert c.shape == (4, 3) and c.dtype == np.uint8
    assert c[0].tolist() == [68, 1, 84] and c[2].tolist() == [253, 231, 37] and c[3].tolist() == [68, 1, 84]
    assert colormap(np.array([-1.0, 2.0]), (0.0, 1.0)).tolist() == [[68, 1, 84], [253, 231, 37]]
    assert colormap(np.ones(3)).tolist() == [[68, 1, 84]] * 3
    assert colormap(np.zeros(0)).shape == (0, 3)


def write_recording(path, steps=3, n=50):
    rng = np.random.default_rng(0)
    kind = np.array([0, 1] * (n // 2), dtype=np.uint8)
    with RerunLog(path) as log:
        for i in range(steps):
            t = 0.5 * i
            log.particles(t, rng.random((n, 3)), rng.random(n), rng.random(n), kind,
                          color_by="speed" if i % 2 else "pressure", radius=0.01)
            log.scalar(t, "gauges/g1", 0.1 * i)
            log.scalar(t, "probes/p1/pressure", 1000.0 + i)
            log.scalar(t, "forces/box", [1.0, 2.0, 3.0])
            log.scalar(t, "wavemaker/piston", 0.01 * i)
    return log


def test_recording_has_entities_timeline_and_blueprint(tmp_path):
    path = tmp_path / "run.rrd"
    write_recording(path)
    data = {c.entity_path: c for c in chunks(path) if not c.is_static}
    assert set(data) == {"/particles", "/gauges/g1", "/probes/p1/pressure", "/forces/box", "/wavemaker/piston"}
    for c in data.values():
        assert TIMELINE in c.timeline_names and c.num_rows == 3
    batch = data["/particles"].to_record_batch()
    assert batch.column(TIMELINE).cast("int64").to_pylist() == [0, 500_000_000, 1_000_000_000]
    colors = batch.column("Points3D:colors")[0].values.to_pylist()
    assert len(colors) == 50 and set(colors[1::2]) == {rgba(SOLID_RGB)} and rgba(SOLID_RGB) not in colors[::2]
    assert data["/forces/box"].to_record_batch().column("Scalars:scalars")[0].as_py() == [1.0, 2.0, 3.0]
    (bp,) = RrdReader(path).blueprints()
    views = {c.entity_path for c in chunks(path, bp)
             if c.entity_path.startswith("/view/") and c.entity_path.count("/") == 2}
    assert len(views) == 1 + len(SERIES_ROOTS)


@pytest.mark.skipif(not RERUN_CLI.exists(), reason="rerun CLI not installed")
def series_rows(path):
    """(entity, sim_time ns, values) of every time-series row of a recording, and the timelines they are on."""
    rows, timelines = [], set()
    for c in chunks(path):
        if c.is_static or c.entity_path == "/particles" or c.entity_path.startswith("/__"):
            continue
        timelines.update(c.timeline_names)
        batch = c.to_record_batch()
        rows += [(c.entity_path, t, repr(v)) for t, v in zip(batch.column(TIMELINE).cast("int64").to_pylist(),
                                                             batch.column("Scalars:scalars").to_pylist())]
    return sorted(rows), timelines


def test_a_file_recording_sends_the_rows_that_logging_each_point_makes(tmp_path):
    """A file-only recording sends its time series SERIES_BATCH points at a time: the same rows (time,
    values, timelines) as one log() per point, which a live stream keeps."""
    batched, single = RerunLog(tmp_path / "b.rrd"), RerunLog(tmp_path / "s.rrd")
    single._series = None
    for log in (batched, single):
        for i in range(2 * SERIES_BATCH + 5):
            t = 0.02 * i + 1e-10 * (i % 7)  # not whole nanoseconds
            log.scalar(t, "gauges/g1", float("nan") if i == 3 else 0.1 * i)
            log.scalar(t, "forces/deck/force", [1.0 * i, -2.0, 3.5])
            if i % 10 == 0:
                log.scalar(t, "wavemaker/piston/command", np.float64(0.01 * i))
        log.close()
    rows, timelines = series_rows(tmp_path / "b.rrd")
    assert (rows, timelines) == series_rows(tmp_path / "s.rrd")
    assert len(rows) == 2 * (2 * SERIES_BATCH + 5) + 14 and timelines == {TIMELINE, LOG_TIME}


def test_rerun_cli_verifies_recording(tmp_path):
    path = tmp_path / "run.rrd"
    write_recording(path)
    env = {**os.environ, "XDG_CONFIG_HOME": str(tmp_path / "config"), "XDG_DATA_HOME": str(tmp_path / "data"),
           "RERUN_ANALYTICS": "0"}  # the CLI keeps analytics config and queued events there
    subprocess.run([RERUN_CLI, "analytics", "disable"], env=env, capture_output=True, timeout=60, check=True)
    verify = subprocess.run([RERUN_CLI, "rrd", "verify", path], env=env, capture_output=True, text=True, timeout=60)
    assert verify.returncode == 0, verify.stderr
    stats = subprocess.run([RERUN_CLI, "rrd", "stats", path], env=env, capture_output=True, text=True, timeout=60)
    assert stats.returncode == 0 and "/particles" in stats.stdout and "/wavemaker/piston" in stats.stdout


def test_scene_markers_become_static_entities(tmp_path):
    markers = [{"ns": "tank", "id": 0, "kind": "LINE_LIST", "rgba": (0.5, 0.5, 0.5, 1), "size": (0.01, 0, 0),
                "points": [(0, 0, 0), (1, 0, 0), (1, 0, 0), (1, 0, 1)]},
               {"ns": "structures", "id": 0, "kind": "CUBE", "rgba": (1, 0.5, 0, 1), "centre": (1, 0, 0.5),
                "size": (0.2, 0.1, 0.4)},
               {"ns": "probes", "id": 0, "kind": "SPHERE_LIST", "rgba": (0, 1, 0, 1), "size": (0.02,) * 3,
                "points": [(0.5, 0, 0.2)]},
               {"ns": "slopes", "id": 0, "kind": "TRIANGLE_LIST", "rgba": (1, 1, 0, 1), "size": (1, 1, 1),
                "points": [(0, 0, 0), (1, 0, 0), (1, 1, 1)]}]
    with RerunLog(tmp_path / "s.rrd") as log:
        log.markers(markers)
    static = {c.entity_path: c for c in chunks(tmp_path / "s.rrd") if c.is_static}
    assert {"/scene/tank/0", "/scene/structures/0", "/scene/probes/0", "/scene/slopes/0"} <= set(static)
    box = static["/scene/structures/0"].to_record_batch()
    assert box.column("Boxes3D:half_sizes")[0].values.to_pylist()[0] == pytest.approx([0.1, 0.05, 0.2])


def test_two_recordings_coexist(tmp_path):
    a, b = RerunLog(tmp_path / "a.rrd", app_id="a"), RerunLog(tmp_path / "b.rrd", app_id="b")
    a.scalar(0.0, "gauges/a", 1.0)
    b.scalar(0.0, "probes/b", 2.0)
    a.close()
    a.close()
    b.close()
    assert {c.entity_path for c in chunks(tmp_path / "a.rrd") if not c.is_static} == {"/gauges/a"}
    assert {c.entity_path for c in chunks(tmp_path / "b.rrd") if not c.is_static} == {"/probes/b"}
    assert RrdReader(tmp_path / "b.rrd").recordings()[0].application_id == "b"


def test_serve_binds_loopback_only_and_accepts_a_client():
    psutil = pytest.importorskip("psutil")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with RerunLog(serve=True, port=port) as server:
        assert server.url == f"rerun+http://127.0.0.1:{port}/proxy"
        listening = [c.laddr for c in psutil.Process().net_connections() if c.status == psutil.CONN_LISTEN]
        assert [(a.ip, a.port) for a in listening if a.port == port] == [("127.0.0.1", port)]
        with RerunLog(connect=server.url, app_id="client") as client:
            client.scalar(0.0, "gauges/g", 1.0)


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError):
        RerunLog()
    with RerunLog(tmp_path / "x.rrd") as log, pytest.raises(ValueError):
        log.particles(0.0, np.zeros((1, 3)), np.zeros(1), np.zeros(1), np.zeros(1), color_by="density")
