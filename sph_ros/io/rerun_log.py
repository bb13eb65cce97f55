"""Headless Rerun recording (.rrd file, viewer connection, or a loopback-only server)."""

from __future__ import annotations

import os
from typing import Sequence

import numpy as np
import rerun as rr

from sph_ros.io.blueprint import blueprint
from sph_ros.io.topics import SERIES_ROOTS

TIMELINE = "sim_time"
#: Colour of particles whose kind is not 0 (walls, structures).
SOLID_RGB = (150, 150, 150)
# viridis sampled at 0, 0.1, ..., 1
_VIRIDIS = np.array([
    [68, 1, 84], [72, 36, 117], [65, 68, 135], [53, 95, 141], [42, 120, 142], [33, 145, 140],
    [34, 168, 132], [68, 191, 112], [122, 209, 81], [189, 223, 38], [253, 231, 37]], dtype=float)


def colormap(values: np.ndarray, value_range: tuple[float, float] | None = None) -> np.ndarray:
    """Viridis RGB (N, 3) uint8; ``value_range`` defaults to the values' min and max."""
    v = np.asarray(values, dtype=float)
    lo, hi = value_range if value_range is not None else (np.nanmin(v), np.nanmax(v)) if v.size else (0, 1)
    x = np.nan_to_num((v - lo) / (hi - lo) if hi > lo else np.zeros_like(v), nan=0.0)
    grid = np.linspace(0.0, 1.0, len(_VIRIDIS))
    return np.stack([np.interp(x, grid, _VIRIDIS[:, c]) for c in range(3)], axis=-1).astype(np.uint8)


class RerunLog:
    """One Rerun recording with its own stream; time is the ``sim_time`` timeline (seconds)."""

    def __init__(self, path: str | os.PathLike | None = None, connect: str | bool | None = None,
                 serve: bool = False, app_id: str = "sph_ros", *, port: int = 9876,
                 series_roots: Sequence[str] = SERIES_ROOTS, z_up: bool = True):
        """``connect``: a viewer URL such as ``rerun+http://127.0.0.1:9876/proxy`` (True: that
        default). ``serve``: host a gRPC server on 127.0.0.1:``port``; its address is ``self.url``."""
        sinks: list = []
        if path is not None:
            sinks.append(rr.FileSink(os.fspath(path)))
        if connect:
            sinks.append(rr.GrpcSink(None if connect is True else connect))
        self.url: str | None = None
        if serve:
            server = rr.GrpcServerSink("127.0.0.1", port)
            self.url = server.uri
            sinks.append(server)
        if not sinks:
            raise ValueError("RerunLog needs a path, connect or serve")
        self.rec = rr.RecordingStream(app_id)
        self.rec.set_sinks(*sinks, default_blueprint=blueprint(series_roots))
        view = rr.ViewCoordinates.RIGHT_HAND_Z_UP if z_up else rr.ViewCoordinates.RIGHT_HAND_Y_UP
        self.rec.log("/", view, static=True)
        self._closed = False

    def particles(self, t: float, positions: np.ndarray, speed: np.ndarray, pressure: np.ndarray,
                  kind: np.ndarray, color_by: str = "speed",
                  value_range: tuple[float, float] | None = None, radius: float | None = None) -> None:
        """Log ``particles`` as Points3D; kind-0 (fluid) coloured by speed or pressure, others grey."""
        if color_by not in ("speed", "pressure"):
            raise ValueError(f"color_by must be 'speed' or 'pressure', not {color_by!r}")
        kind = np.asarray(kind)
        fluid = kind == 0
        colors = np.empty((len(kind), 3), dtype=np.uint8)
        colors[:] = SOLID_RGB
        values = np.asarray(speed if color_by == "speed" else pressure)[fluid]
        colors[fluid] = colormap(values, value_range)
        self.rec.set_time(TIMELINE, duration=t)
        self.rec.log("particles", rr.Points3D(positions, colors=colors, radii=radius))

    def markers(self, markers: Sequence[dict]) -> None:
        """Log marker dicts (io.messages.marker_array's) as static entities scene/<ns>/<id>: cubes as
        boxes, line lists as segments, sphere lists as points, triangle lists as meshes."""
        for mk in markers:
            rgba = [int(round(255 * float(v))) for v in np.float32(mk["rgba"])]  # ColorRGBA's float32, as sent
            pts = np.array(mk.get("points", ()), dtype=float).reshape(-1, 3)
            centre = [float(c) for c in mk.get("centre", (0.0, 0.0, 0.0))]
            size = np.array(mk["size"], dtype=float)
            archetype = {
                "CUBE": lambda: rr.Boxes3D(centers=[centre], half_sizes=[0.5 * size], colors=[rgba]),
                "LINE_LIST": lambda: rr.LineStrips3D(pts.reshape(-1, 2, 3), colors=[rgba], radii=0.5 * size[0]),
                "SPHERE_LIST": lambda: rr.Points3D(pts, colors=[rgba], radii=0.5 * size[0]),
                "TRIANGLE_LIST": lambda: rr.Mesh3D(vertex_positions=pts, vertex_colors=[rgba] * len(pts)),
            }.get(mk["kind"])
            if archetype is not None:
                self.rec.log(f"scene/{mk['ns']}/{int(mk['id'])}", archetype(), static=True)

    def scalar(self, t: float, path: str, value: float | Sequence[float]) -> None:
        """Log one point (or several series) of a time series at ``path``, e.g. ``gauges/g1``."""
        self.rec.set_time(TIMELINE, duration=t)
        self.rec.log(path, rr.Scalars(value))

    def close(self) -> None:
        """Flush and detach all sinks (writes the .rrd footer, stops a server). Idempotent."""
        if not self._closed:
            self._closed = True
            self.rec.flush()
            self.rec.disconnect()

    def __enter__(self) -> RerunLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
