"""Faults of a headless run: blow-up, Ctrl-C, SIGTERM, SIGHUP (while stepping and during set-up), a
full disk (with and without the MCAP log), a failing recording, a bug, fluid that all leaves, a hard
kill and a damaged log. The summary says what happened (where one can be written, which the space
reserved for it makes nearly always), the exit code says which verdict, and the log keeps every
output up to the fault (after a hard kill or damage: up to the last whole chunk)."""
import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader

from sph_ros import exit_codes
from sph_ros.io import messages as m
from sph_ros.io import topics as tp
from sph_ros.io.mcap_log import read_messages, recover, time_origin
from sph_ros.run import run
from tests.test_bad_input import BASE

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "config" / "stability" / "dam_break.yaml"
EVERY = 0.002  # particle clouds every 2 ms of simulated time: chunks fill within seconds
LOGGED = ["output.mcap=true", f"output.particles_every={EVERY}", "output.sample_every=0.002"]


def _env():
    env = dict(os.environ, NUMBA_NUM_THREADS="1", PYTHONPATH=str(ROOT))
    return env


def _start(out, *sets, t_end=20.0):
    args = [sys.executable, "-m", "sph_ros.cli", "run", str(SCENE), "--out", str(out), "--quiet",
            "--t-end", str(t_end)]
    for s in LOGGED + list(sets):
        args += ["--set", s]
    return subprocess.Popen(args, cwd=ROOT, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _wait_for_log(out, min_bytes, proc, timeout=120.0):
    mcap = out / "log" / "log_0.mcap"
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if mcap.exists() and mcap.stat().st_size >= min_bytes:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.2)
    pytest.fail(f"{mcap} did not reach {min_bytes} bytes in {timeout} s")


def _clouds(out):
    """Times (s) of the particle clouds in the log, which must be every EVERY from t = 0, without a gap."""
    times = [x.log_time * 1e-9 for x in read_messages(out / "log") if x.topic == tp.PARTICLES]
    assert times and times[0] == 0.0
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert max(gaps) < 2.0 * EVERY, "a cloud is missing from the log"
    return times


def _last_diagnostic(out):
    diag = [x for x in read_messages(out / "log") if x.topic == tp.DIAGNOSTICS]
    return m.decode(diag[-1].type_name, diag[-1].data).status[0]


def test_blow_up_is_reported_in_summary_and_log(tmp_path):
    """A fixed dt of 3x the limit (allowed explicitly) blows up: the summary and the last /diagnostics
    message (level ERROR) name the time, the step, the particle and the criterion; the log is closed
    and holds every cloud up to that step."""
    out = tmp_path / "run"
    summary = run(SCENE, out, LOGGED + ["time.allow_unstable_dt=true", "time.dt=0.00135"], t_end=1.0,
                  progress=False)
    assert summary["verdict"] == "unstable"
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["verdict"] == "unstable" and on_disk["reason"] == summary["reason"]
    reason = summary["reason"]
    assert "density outside the allowed band" in reason or "non-finite" in reason
    assert f"step {summary['steps']}" in reason and "at particle" in reason and "t = " in reason
    status = _last_diagnostic(out)
    assert status.level == 2 and status.message == reason  # diagnostic_msgs ERROR
    times = _clouds(out)
    assert times[-1] - 1e-9 <= summary["sim_time_s"] < times[-1] + 2 * EVERY  # log times are whole ns


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=["ctrl-c", "sigterm", "sighup"])
def test_signal_stops_cleanly(tmp_path, sig):
    out = tmp_path / "run"
    proc = _start(out)
    _wait_for_log(out, 1, proc)
    time.sleep(2.0)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == exit_codes.INTERRUPTED, stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "interrupted"
    assert summary["reason"] == f"interrupted by {signal.Signals(sig).name}"
    assert "verdict: interrupted" in stdout
    status = _last_diagnostic(out)
    assert status.level == 1 and status.message == summary["reason"]  # WARN
    times = _clouds(out)
    assert times[-1] - 1e-9 <= summary["sim_time_s"] < times[-1] + 2 * EVERY  # log times are whole ns
    assert (out / "measurements.csv").read_text().count("\n") >= len(times) - 1


def test_hard_kill_keeps_every_chunk_written(tmp_path):
    """SIGKILL: no summary can be written; read_messages gets every message up to the last complete
    chunk, gap-free, and recover() rewrites the bag as a valid MCAP with those messages."""
    out = tmp_path / "run"
    proc = _start(out)
    _wait_for_log(out, 200_000, proc)
    proc.kill()
    proc.wait(timeout=60)
    assert not (out / "summary.json").exists()  # nothing says the run is complete
    times = _clouds(out)
    n = len(list(read_messages(out / "log")))
    assert len(times) > 10
    rec = recover(out / "log")
    assert rec == n and rec.complete, rec.describe()
    assert len(list(read_messages(out / "log"))) == n
    from mcap.reader import make_reader

    with open(out / "log" / "log_0.mcap", "rb") as f:
        assert make_reader(f).get_summary().statistics.message_count == n


def _can_mount_tmpfs(path):
    if os.geteuid() != 0:
        return False
    return subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(path)],
                          capture_output=True).returncode == 0


def test_full_disk(tmp_path):
    """A 1 MB filesystem fills up: the run stops with verdict 'failed' naming the write error, and the
    log keeps what reached the disk. The summary goes to summary.json if there is room for it, else
    to stderr."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if not _can_mount_tmpfs(disk):
        pytest.skip("cannot mount a small tmpfs here (needs root); test_failing_write covers the same path")
    try:
        out = disk / "run"
        proc = _start(out)
        stdout, stderr = proc.communicate(timeout=300)
        assert proc.returncode == exit_codes.FAILED, stderr
        assert "Traceback" not in stderr
        summary = json.loads((out / "summary.json").read_text())  # in the space reserved for it at the start
        assert summary["verdict"] == "failed"
        assert "No space left on device" in summary["reason"]
        assert "verdict: failed" in stdout
        _clouds(out)
    finally:
        subprocess.run(["umount", str(disk)], check=True)


def test_full_disk_with_the_recording_only(tmp_path):
    """MCAP off, Rerun on: Rerun's file writer dies in its own thread when the disk fills; the run stops
    with verdict 'failed' naming the recording, and the summary is still written."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if not _can_mount_tmpfs(disk):
        pytest.skip("cannot mount a small tmpfs here (needs root); test_failing_recording covers the same path")
    try:
        out = disk / "run"
        proc = _start(out, "output.mcap=false", "output.rerun=true")
        stdout, stderr = proc.communicate(timeout=300)
        assert proc.returncode == exit_codes.FAILED, stderr
        assert "Traceback" not in stderr
        summary = json.loads((out / "summary.json").read_text())
        assert summary["verdict"] == "failed" and "recording.rrd" in summary["reason"], summary["reason"]
        assert summary["steps"] > 0 and "verdict: failed" in stdout
    finally:
        subprocess.run(["umount", str(disk)], check=True)


def test_failing_write(tmp_path, monkeypatch):
    """The same fault injected in-process: the log's file write raises ENOSPC once 1 MB has been written."""
    from sph_ros.io import mcap_log

    written = {"n": 0}
    real_write = mcap_log._FlushingFile.write

    def write(self, data):
        written["n"] += len(data)
        if written["n"] > 1_000_000:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(self, data)

    monkeypatch.setattr(mcap_log._FlushingFile, "write", write)
    out = tmp_path / "run"
    summary = run(SCENE, out, LOGGED, t_end=5.0, progress=False)
    assert summary["verdict"] == "failed"
    assert "No space left on device" in summary["reason"] and "writing outputs" in summary["reason"]
    assert json.loads((out / "summary.json").read_text())["verdict"] == "failed"
    times = _clouds(out)
    assert 0.0 < times[-1] <= summary["sim_time_s"] + 1e-9


# --- in-process faults, on a small scene: deterministic, each a few seconds --------------------------------
def _scene_file(tmp_path, **changes):
    import yaml

    doc = {**BASE, **changes}
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def _cli(*args):
    from sph_ros.cli import main as cli_main

    return cli_main(["run", *map(str, args), "--quiet"])


def _closed_log(out):
    """The log was closed properly (summary section and footer written), not merely cut off."""
    from mcap.reader import make_reader

    with open(out / "log" / "log_0.mcap", "rb") as f:
        return make_reader(f).get_summary() is not None


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=["ctrl-c", "sigterm", "sighup"])
def test_signal_during_set_up(tmp_path, monkeypatch, sig):
    """A stop signal while the particles are built: set-up ends at once, summary.json says interrupted
    during set-up, the exit code is INTERRUPTED, the folder's lock is gone and no output looks complete."""
    import sph_ros.simulation as simulation

    real = simulation.build_setup

    def build_setup(scene):
        os.kill(os.getpid(), sig)  # delivered to this (the main) thread before build_setup goes on
        return real(scene)

    monkeypatch.setattr(simulation, "build_setup", build_setup)
    out = tmp_path / "run"
    assert _cli(_scene_file(tmp_path), "--out", out) == exit_codes.INTERRUPTED
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "interrupted"
    assert summary["reason"] == f"during set-up: interrupted by {signal.Signals(sig).name}"
    assert summary["steps"] == 0 and summary["samples"] == 0
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]


def test_signal_once_the_outputs_exist(tmp_path, monkeypatch):
    """SIGINT during the first outputs (t = 0, still set-up): the log is closed with what it holds."""
    from sph_ros.simulation import Simulation

    real = Simulation.emit
    calls = []

    def emit(self):
        calls.append(1)
        if len(calls) == 1:
            os.kill(os.getpid(), signal.SIGINT)
        return real(self)

    monkeypatch.setattr(Simulation, "emit", emit)
    out = tmp_path / "run"
    assert _cli(_scene_file(tmp_path), "--out", out, "--set", "output.mcap=true") == exit_codes.INTERRUPTED
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "interrupted" and "during set-up" in summary["reason"]
    assert _closed_log(out)


def test_sighup_while_stepping(tmp_path, monkeypatch):
    from sph_ros.simulation import Simulation

    real = Simulation.step

    def step(self):
        real(self)
        if self.solver.steps == 20:
            os.kill(os.getpid(), signal.SIGHUP)

    monkeypatch.setattr(Simulation, "step", step)
    out = tmp_path / "run"
    assert _cli(_scene_file(tmp_path), "--out", out, "--set", "output.mcap=true") == exit_codes.INTERRUPTED
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "interrupted" and summary["reason"] == "interrupted by SIGHUP"
    assert summary["steps"] == 20 and _closed_log(out)
    assert _last_diagnostic(out).message == "interrupted by SIGHUP"


def test_any_other_exception_leaves_a_summary(tmp_path, monkeypatch, capsys):
    """A bug (here a ValueError from the measurements at the 5th sample): verdict failed with the error
    as its reason, the log closed up to the last sample, exit code FAILED, the traceback on stderr."""
    from sph_ros.measure import Measurements

    real = Measurements.sample
    calls = []

    def sample(self):
        calls.append(1)
        if len(calls) == 5:
            raise ValueError("a bug in a measurement")
        return real(self)

    monkeypatch.setattr(Measurements, "sample", sample)
    out = tmp_path / "run"
    assert _cli(_scene_file(tmp_path), "--out", out, "--set", "output.mcap=true") == exit_codes.FAILED
    assert "ValueError: a bug in a measurement" in capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "failed"
    assert summary["reason"] == "internal error: ValueError: a bug in a measurement"
    assert summary["samples"] == 4 and _closed_log(out)
    gauges = [x for x in read_messages(out / "log") if x.topic.startswith("/sph/gauges/")]
    assert len(gauges) == 4
    assert (out / "measurements.csv").read_text().count("\n") == 1 + 4


def test_fluid_that_all_leaves_ends_with_a_verdict(tmp_path):
    """No walls and a domain just around the water: it falls out within 0.1 s. The run ends unstable
    with the reason, not with a crash, and the summary counts the particles removed."""
    path = _scene_file(tmp_path, tank={"min": [0.0, 0.0], "max": [1.0, 0.6], "walls": []},
                       fluid=[{"min": [0.0, 0.05], "max": [0.2, 0.09]}], domain={"min": [-0.1, 0.0], "max": [0.3, 0.2]},
                       measurements={}, time={"t_end": 1.0})
    out = tmp_path / "run"
    assert _cli(path, "--out", out, "--set", "output.mcap=true") == exit_codes.UNSTABLE
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "unstable" and "no fluid left in the domain" in summary["reason"]
    assert summary["particles"]["fluid"] == 0 and summary["particles"]["removed"] == 20  # 10 x 2 particles
    assert 0.0 < summary["sim_time_s"] < 0.5 and _closed_log(out)
    assert _last_diagnostic(out).level == 2  # ERROR, with the same reason
    assert _last_diagnostic(out).message == summary["reason"]


def test_failing_recording(tmp_path, monkeypatch):
    """Rerun's writer failing at close (what a full disk does): verdict failed naming recording.rrd and
    the error, the summary written, the MCAP log closed."""
    from sph_ros.io.rerun_log import RerunLog

    def close(self):
        raise RuntimeError("File-writer thread shut down prematurely")

    monkeypatch.setattr(RerunLog, "close", close)
    out = tmp_path / "run"
    assert _cli(_scene_file(tmp_path), "--out", out, "--set", "output.mcap=true", "--set", "output.rerun=true",
                "--t-end", "0.01") == exit_codes.FAILED
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "failed"
    assert summary["reason"].startswith("closing recording.rrd: File-writer thread shut down prematurely")
    assert _closed_log(out)


def test_a_live_stream_failing_does_not_change_the_verdict(tmp_path, monkeypatch):
    """A viewer connection (no recording file) that fails: a warning in the summary, the verdict stays."""
    from sph_ros.io.rerun_log import RerunLog
    from sph_ros.scene import load_scene
    from sph_ros.simulation import Simulation

    def init(self, path=None, connect=None, serve=False, app_id="sph_ros", **kw):  # no real connection
        import rerun as rr

        assert path is None and connect
        self.url, self.rec, self._closed = None, rr.RecordingStream(app_id), False
        self.memory = self.rec.memory_recording()

    def close(self):
        raise RuntimeError("connection lost")

    monkeypatch.setattr(RerunLog, "__init__", init)
    monkeypatch.setattr(RerunLog, "close", close)
    sim = Simulation(load_scene(dict(BASE)), tmp_path / "run", rerun_connect="rerun+http://127.0.0.1:9/proxy")
    for _ in range(3):
        sim.step()
    summary = sim.close()
    assert summary["verdict"] == "stable" and summary["warnings"] == ["rerun stream: connection lost"]


def test_a_taken_serve_port_is_refused_before_the_run(tmp_path, monkeypatch):
    import socket

    import sph_ros.simulation as simulation
    from sph_ros.outdir import OutputError
    from sph_ros.scene import load_scene

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        monkeypatch.setattr(simulation, "RERUN_PORT", s.getsockname()[1])
        with pytest.raises(OutputError, match=r"rerun_serve: port \d+ on 127.0.0.1 is in use"):
            simulation.Simulation(load_scene(dict(BASE)), tmp_path / "run", rerun_serve=True)
    assert not (tmp_path / "run").exists()


# --- a damaged log ------------------------------------------------------------------------------------------
def _chunks(path):
    """(start, end, messages) of every chunk of an MCAP, read independently of sph_ros (mcap's own
    record parser)."""
    import io
    import struct

    from mcap.data_stream import ReadDataStream
    from mcap.records import Chunk
    from mcap.stream_reader import breakup_chunk

    out = []
    data = path.read_bytes()
    pos = 8
    while pos + 9 <= len(data):
        op, n = struct.unpack_from("<BQ", data, pos)
        if op in (0x02, 0x0F):
            break
        if op == 0x06:
            chunk = Chunk.read(ReadDataStream(io.BytesIO(data[pos + 9:pos + 9 + n])))
            out.append((pos, pos + 9 + n, sum(r.__class__.__name__ == "Message" for r in breakup_chunk(chunk))))
        pos += 9 + n
    return out


@pytest.mark.parametrize("where", [0.5, 0.2, 0.8])
def test_recover_keeps_every_chunk_before_a_flipped_byte(tmp_path, where):
    from sph_ros.io.mcap_log import Rosbag2Log

    folder = tmp_path / "log"
    origin = 1_750_000_000_000_000_000  # the wall-clock time a run started: its log's time origin
    with Rosbag2Log(folder, chunk_size=4096, time_origin_ns=origin) as log:
        log.add_topic("/a", m.TYPES["float64"])
        for i in range(3000):
            log.write("/a", i * 1e-3, m.float64(float(i)))
    path = folder / "log_0.mcap"
    chunks = _chunks(path)
    assert len(chunks) > 10
    k = int(where * len(chunks))
    start, end, _ = chunks[k]
    flip = (start + end) // 2
    data = bytearray(path.read_bytes())
    data[flip] ^= 0xFF
    path.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="is corrupt"):  # a plain read does not pass damage off as data
        list(read_messages(folder))
    rec = recover(folder)
    kept = sum(c[2] for c in chunks[:k])
    assert rec == kept and not rec.complete
    assert rec.salvage.offset == start and rec.salvage.chunks == k
    assert f"stopped at byte {start} of {len(data)}" in rec.describe() and f"chunk {k + 1}" in rec.describe()
    got = list(read_messages(folder))  # now a valid bag holding exactly the messages before the damage
    assert len(got) == kept and [x.log_time for x in got] == [round(i * 1e6) for i in range(kept)]
    assert time_origin(folder) == origin  # salvaged with its time origin, the old record not copied twice
    with open(path, "rb") as f:
        r = make_reader(f)
        assert [md.name for md in r.iter_metadata()].count("sph_ros_time_origin") == 1
        assert [msg.log_time for _, _, msg in r.iter_messages()][:3] == [origin + i * 10 ** 6 for i in range(3)]


def test_signal_during_the_first_step_the_jit_compile(tmp_path, monkeypatch):
    """The first step compiles the kernels (minutes on a cold cache): a signal then ends the run at once."""
    from sph_ros.core.solver import Solver

    real = Solver.step

    def step(self):
        if self.steps == 0:
            os.kill(os.getpid(), signal.SIGTERM)
        return real(self)

    monkeypatch.setattr(Solver, "step", step)
    out = tmp_path / "run"
    assert _cli(_scene_file(tmp_path), "--out", out, "--set", "output.mcap=true") == exit_codes.INTERRUPTED
    summary = json.loads((out / "summary.json").read_text())
    assert summary["verdict"] == "interrupted" and summary["reason"] == "interrupted by SIGTERM"
    assert summary["steps"] == 0 and summary["samples"] == 1 and _closed_log(out)
