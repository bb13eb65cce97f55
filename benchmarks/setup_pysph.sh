#!/bin/sh
# Install PySPH (the peer of `sph-ros bench`) into its own venv, apart from the project's environment.
# Usage: sh benchmarks/setup_pysph.sh [VENV]   (default /tmp/pysph-venv); then
#        sph-ros bench --peer-python VENV/bin/python
set -e
VENV=${1:-/tmp/pysph-venv}
python3.11 -m venv "$VENV"
"$VENV/bin/pip" install numpy cython mako cyarray compyle pytools beaker h5py wheel "setuptools<70"
"$VENV/bin/pip" install --no-build-isolation pysph
"$VENV/bin/python" -c "import pysph; print('PySPH', pysph.__version__, 'in', '$VENV')"
