"""Post-processing of cleave output: thermo logs, text and local dumps, stress-strain observables, plots.

Runs with Debian's python3 and numpy/scipy/matplotlib only (``/usr/bin/python3``). Modules:

* :mod:`cleave_post.logfile` - ``read_log(path)``: every thermo block of ``log.cleave`` as dicts of arrays.
* :mod:`cleave_post.dump` - ``read_dump``/``read_series``/``read_frame``: atom and local dump snapshots.
* :mod:`cleave_post.observables` - peak strength, moduli, Poisson's ratio, the five stages of the curve.
* :mod:`cleave_post.plots`, :mod:`cleave_post.sweep` - the figures drawn by ``tools/cleave_plot.py``.
"""
from .logfile import read_log, thermo, find_column, ThermoBlock, LogError  # noqa: F401
from .dump import read_dump, read_series, read_frame, iter_dump, dump_files, Frame, DumpError  # noqa: F401
from .observables import (peak, tangent_modulus, secant_modulus, poisson_ratio, volumetric_strain,  # noqa: F401
                          stages, post_peak_drop)

__version__ = "0.1.0"
