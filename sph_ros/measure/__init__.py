"""Measurements shared by the headless run and the node: gauges, probes, forces."""
from .sampler import Measurements

__all__ = ["Measurements"]
