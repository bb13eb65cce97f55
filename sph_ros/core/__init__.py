"""Numerical core: SPHysics-style weakly-compressible SPH. Imports no ROS."""
