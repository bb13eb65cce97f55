"""Validation against the seed's experiments and analytical references: the cases, their metrics,
the runs at several resolutions and the error-against-run-time report (`sph-ros validate`)."""
