"""Default Rerun layout: particles and the scene in 3D, one time-series view per series root (the
registry's, sph_ros.io.topics.SERIES_ROOTS)."""

from __future__ import annotations

from typing import Sequence

import rerun.blueprint as rrb


def blueprint(series_roots: Sequence[str]) -> rrb.Blueprint:
    """3D view of everything but the series roots, beside a column of time-series views."""
    spatial = rrb.Spatial3DView(name="particles", origin="/",
                                contents=["+ /**", *[f"- /{r}/**" for r in series_roots]])
    series = [rrb.TimeSeriesView(name=r, origin=f"/{r}") for r in series_roots]
    return rrb.Blueprint(rrb.Horizontal(spatial, rrb.Vertical(*series), column_shares=[3, 2]),
                         collapse_panels=True)
