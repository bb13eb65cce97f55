"""Faults of a headless run: blow-up, Ctrl-C, SIGTERM, a full disk and a hard kill. The summary says
what happened (where one can be written) and the log keeps every output up to the fault (after a
hard kill: up to the last chunk written)."""
import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sph_ros.io import messages as m
from sph_ros.io import topics as tp
from sph_ros.io.mcap_log import read_messages, recover
from sph_ros.run import run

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


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_signal_stops_cleanly(tmp_path, sig):
    out = tmp_path / "run"
    proc = _start(out)
    _wait_for_log(out, 1, proc)
    time.sleep(2.0)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 1, stderr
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
    assert not (out / "summary.json").exists()
    times = _clouds(out)
    n = len(list(read_messages(out / "log")))
    assert len(times) > 10
    assert recover(out / "log") == n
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
        assert proc.returncode == 1, stderr
        assert "Traceback" not in stderr
        if (out / "summary.json").exists():
            summary = json.loads((out / "summary.json").read_text())
        else:
            summary = json.loads(stderr[stderr.index("summary:") + len("summary:"):])
        assert summary["verdict"] == "failed"
        assert "No space left on device" in summary["reason"]
        assert "verdict: failed" in stdout
        _clouds(out)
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
