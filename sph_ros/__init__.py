"""sph_ros: a weakly-compressible SPH solver (SPHysics formulation) with a ROS 2 co-simulation node."""

__version__ = "0.1.0"
