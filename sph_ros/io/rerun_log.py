"""Headless Rerun recording (.rrd file, viewer connection, or a loopback-only server)."""

from __future__ import annotations

import os
import time
from typing import Sequence

import numpy as np
import rerun as rr

from sph_ros.io.blueprint import blueprint
from sph_ros.io.topics import SERIES_ROOTS

TIMELINE = "sim_time"
LOG_TIME = "log_time"  # the wall-clock timeline rerun's log() adds to every row
#: Points of one time series a file-only recording sends in one call (rerun's log() costs about as
#: much per point as send_columns() does per call).
SERIES_BATCH = 64
#: Colour of particles whose kind is not 0 (walls, structures).
SOLID_RGB = (150, 150, 150)
# viridis sampled at 0, 0.1, ..., 1
_VIRIDIS = np.array([
    [68, 1, 84], [72, 36, 117], [65, 68, 135], [53, 95, 141], [42, 120, 142], [33, 145, 140],
    [34, 168, 132], [68, 191, 112], [122, 209, 81], [189, 223, 38], [253, 231, 37]], dtype=float)


#: viridis at 256 levels, linear between the samples above: one table lookup per point
_LUT = np.stack([np.interp(np.linspace(0.0, 1.0, 256), np.linspace(0.0, 1.0, len(_VIRIDIS)), _VIRIDIS[:, c])
                 for c in range(3)], axis=-1).astype(np.uint8)


def colormap(values: np.ndarray, value_range: tuple[float, float] | None = None) -> np.ndarray:
    """Viridis RGB (N, 3) uint8 at 256 levels; ``value_range`` defaults to the values' min and max; NaN
    takes the lowest colour."""
    v = np.asarray(values, dtype=float)
    lo, hi = value_range if value_range is not None else (np.nanmin(v), np.nanmax(v)) if v.size else (0, 1)
    scale = 255.0 / (hi - lo) if hi > lo else 0.0
    level = np.nan_to_num((v - lo) * scale + 0.5, nan=0.0)
    return _LUT[np.clip(level, 0.0, 255.0).astype(np.intp)]


class RerunLog:
    """One Rerun recording with its own stream; time is the ``sim_time`` timeline (seconds). A recording
    to a file only (nobody watches it live) keeps the points of each time series and sends them
    SERIES_BATCH at a time, and the rest at close."""

    _series = None  # path -> ([sim ns], [log ns], [values]) not sent yet; None: each point at once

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
        if path is not None and not connect and not serve:
            self._series = {}

    @classmethod
    def to_file(cls, rec: rr.RecordingStream, path: str | os.PathLike) -> RerunLog:
        """A recording to a new file on an existing stream (one reused from an earlier run)."""
        log = cls.__new__(cls)
        log.url, log.rec, log._closed, log._series = None, rec, False, {}
        rec.set_sinks(rr.FileSink(os.fspath(path)))
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        return log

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
        if self._series is None:
            self.rec.set_time(TIMELINE, duration=t)
            self.rec.log(path, rr.Scalars(value))
            return
        sim_ns, log_ns, values = self._series.setdefault(path, ([], [], []))
        sim_ns.append(round(1e9 * float(t)))  # as set_time turns seconds into its nanoseconds
        log_ns.append(time.time_ns())
        values.append(value)
        if len(values) >= SERIES_BATCH:
            self._send_series(path)

    def _send_series(self, path: str) -> None:
        """The kept points of one series as the rows log() would have made: sim_time, log_time, values."""
        sim_ns, log_ns, values = self._series.pop(path)
        per_row = np.array(values, dtype=float).reshape(len(values), -1)
        self.rec.send_columns(
            path, indexes=[rr.TimeColumn(TIMELINE, duration=np.array(sim_ns).astype("timedelta64[ns]")),
                           rr.TimeColumn(LOG_TIME, timestamp=np.array(log_ns).astype("datetime64[ns]"))],
            columns=rr.Scalars.columns(scalars=per_row.ravel()).partition([per_row.shape[1]] * len(per_row)))

    def _send_all_series(self) -> None:
        """Send every kept point of the time series."""
        for path in list(self._series or ()):
            self._send_series(path)

    def close(self) -> None:
        """Send the kept points, flush and detach all sinks (writes the .rrd footer, stops a server).
        Idempotent."""
        if not self._closed:
            self._closed = True
            self._send_all_series()
            self.rec.flush()
            self.rec.disconnect()

    def __enter__(self) -> RerunLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
