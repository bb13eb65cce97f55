"""The example controller's parameters give the signals they name (checked against their formulas,
with no ROS graph: the node is built in its own context and never spun)."""
import math
from pathlib import Path

import pytest

from sph_ros import ros_env

ros_env.apply_defaults()

import rclpy  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from sph_ros.node.controller import ControllerNode, ParameterError  # noqa: E402

DOMAIN = 99
SCENE = str(Path(__file__).resolve().parent.parent / "config" / "wave_flume_deck_2d.yaml")


@pytest.fixture
def make():
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=DOMAIN)
    nodes = []

    def build(**params):
        node = ControllerNode(context=ctx, parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])
        nodes.append(node)
        return node

    yield build
    for n in nodes:
        n.destroy_node()
    rclpy.shutdown(context=ctx)


def test_sine(make):
    node = make(signal="sine", stroke=0.1, period=2.0, ramp=0.0)
    assert node.topic == "/sph/wavemaker/piston/command"
    assert node.script.displacement(0.5) == pytest.approx(0.05)  # S/2 sin(2 pi t/T) at a quarter period


def test_segments(make):
    node = make(signal="segments", **{"segments.period": [1.0, 0.5], "segments.stroke": [0.1, 0.04],
                                     "segments.cycles": [4.0, 4.0]}, blend=0.05)
    # eqs. 19-22: well inside a segment its tanh window is 1 and the other's 0
    assert node.script.displacement(2.25) == pytest.approx(0.05, abs=1e-6)
    assert node.script.displacement(4.0 + 0.125 + 0.5) == pytest.approx(0.02, abs=1e-6)


def test_solitary_stroke_is_goring(make):
    h, d = 0.05, 0.4
    node = make(signal="solitary", height=h, depth=d)
    # Goring (1978): the paddle pushes the wave's volume 2H/k, so its total stroke is sqrt(16 H d / 3)
    assert node.script.displacement(1e3) == pytest.approx(math.sqrt(16 * h * d / 3), rel=0.01)


def test_scene_signal(make):
    node = make(scene=SCENE)
    assert node.script.kind == "sine" and node.script.spec["period"] == 1.2


@pytest.mark.parametrize("params, named", [
    ({"signal": "square"}, "parameter signal"),
    ({"signal": "sine", "period": -1.0}, "parameter period"),
    ({"signal": "segments", "segments.period": [1.0, 2.0]}, "segments.period"),
    ({"scene": SCENE, "wavemaker": "flap"}, "parameter wavemaker"),
])
def test_bad_parameters_are_named(make, params, named):
    with pytest.raises(ParameterError, match=named):
        make(**params)
