"""Bounded memory: the measurement records go to the CSV and the log instead of piling up in memory
(unless a caller keeps them), and a reset (a new episode: a new Simulation into reset_<n>/, as the
node does) does not leave its Rerun stream behind.

Bounds: after a warm-up, 100 more episodes may add at most 15 MB of resident memory (0.15 MB each;
before, each kept a Rerun stream of 1.2 MB: 120 MB), with every output on (MCAP log, Rerun recording,
CSV); and 100 000 more samples at most 10 MB (100 B each; before, every record stayed in memory, some
2 KB each: 200 MB). The samples are the pipeline's own (Simulation.sample: records, topics, MCAP log,
CSV) with the kernel sums of the measurements left out (a synthetic record, so 100 000 samples take
seconds) and without the Rerun mirror: rerun-sdk's own buffers grow by some 25 MB over the first
100 000 samples of a stream and then level off (measured with 0.41: +1 MB per further 25 000), which
is the library's and would need a far longer warm-up than a unit test can afford."""
import gc

import numpy as np
import psutil
import pytest

from sph_ros.scene import load_scene
from sph_ros.simulation import Records, Simulation
from tests.test_bad_input import BASE

MB = 1e6
ALL_OUTPUTS = ["output.mcap=true", "output.rerun=true"]


def _rss():
    gc.collect()
    return psutil.Process().memory_info().rss


def test_records_are_streamed_unless_kept():
    r = Records()
    for i in range(5):
        r.append({"t": i})
    assert len(r) == 5 and r[-1] == {"t": 4}
    with pytest.raises(RuntimeError, match="keep_records=True"):
        list(r)
    with pytest.raises(RuntimeError, match="keep_records=True"):
        r[0]
    kept = Records(keep=True)
    for i in range(5):
        kept.append({"t": i})
    assert [x["t"] for x in kept] == [0, 1, 2, 3, 4] and kept[2] == {"t": 2}


def test_a_simulation_keeps_its_records_only_when_asked(tmp_path):
    scene = load_scene(dict(BASE), ["output.sample_every=0.001"])
    sim = Simulation(scene, tmp_path / "a")
    for _ in range(30):
        sim.step()
    sim.close()
    assert len(sim.records) > 1 and not sim.records._kept
    kept = Simulation(scene, tmp_path / "b", keep_records=True)
    for _ in range(30):
        kept.step()
    kept.close()
    assert len(kept.records) == len(sim.records) == len(list(kept.records))
    assert kept.records[-1]["t"] == sim.records[-1]["t"]


def test_100_resets_keep_rss_flat(tmp_path):
    scene = load_scene(dict(BASE), ALL_OUTPUTS)

    def episode(k):
        sim = Simulation(scene, tmp_path / f"reset_{k}")
        for _ in range(2):
            sim.step()
        sim.close()

    for k in range(10):  # warm-up: compiled kernels, the first stream and its blueprint, allocator pools
        episode(k)
    before = _rss()
    for k in range(10, 110):
        episode(k)
    grown = _rss() - before
    assert grown < 15 * MB, f"100 resets grew the resident set by {grown / MB:.1f} MB"
    assert (tmp_path / "reset_109" / "recording.rrd").stat().st_size > 0
    assert (tmp_path / "reset_109" / "blueprint.rbl").stat().st_size > 0  # the reused stream's layout


def test_100_in_place_resets_keep_rss_flat(tmp_path):
    sim = Simulation(load_scene(dict(BASE), ALL_OUTPUTS), tmp_path / "run")
    for _ in range(10):
        sim.reset()
        sim.step()
    before = _rss()
    for _ in range(100):
        sim.reset()
        sim.step()
    grown = _rss() - before
    sim.close()
    assert grown < 15 * MB, f"100 resets grew the resident set by {grown / MB:.1f} MB"


def test_100000_samples_keep_rss_flat(tmp_path, monkeypatch):
    scene = load_scene(dict(BASE), ["output.mcap=true", "measurements.probes=[{name: p, point: [0.1, 0.1]}]",
                                    "structures=[{name: s, min: [0.6, 0], max: [0.7, 0.1]}]"])
    sim = Simulation(scene, tmp_path / "run")
    clock = {"t": 0.0}
    z, f = np.array([0.05]), np.zeros((1, 3))

    def sample():  # the record Measurements.sample would make, without the kernel sums
        clock["t"] += 1e-4
        return {"t": clock["t"], "gauges": {"g1": (0.5, 0.0, 1e-3)}, "probes": {"p": np.array([0.1, 0.0, 0.2])},
                "pressure_probes": {}, "structures": {"s": (np.array([1.0, 0.0, 2.0]), np.zeros(3))},
                "structures_fluid_side": {"s": (np.array([1.0, 0.0, 2.0]), np.zeros(3))},
                "structure_profiles": {"s": (z, f)}, "wavemakers": {}}

    monkeypatch.setattr(sim.measure, "sample", sample)
    for _ in range(10_000):
        sim.sample()
    before = _rss()
    for _ in range(100_000):
        sim.sample()
    grown = _rss() - before
    summary = sim.close()
    assert summary["verdict"] == "stable" and summary["samples"] == 110_001
    assert grown < 10 * MB, f"100 000 samples grew the resident set by {grown / MB:.1f} MB"
    assert (tmp_path / "run" / "measurements.csv").read_text().count("\n") == 1 + 110_001
