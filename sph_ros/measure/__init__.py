"""Measurements shared by the headless run and the node: gauges, probes, forces."""
from .sampler import Measurements, still_level

__all__ = ["Measurements", "still_level"]
