"""afms head: the head's heave and pitch under the acoustic drive (Sec 3.2, Eq 3.1-3.3).

The folder (the registry names its public face; nothing is imported here, so importing the package is cheap):

- ``case.py``: ``HeadCase``, the schema of a head case file (fluid, head, acoustic actuation); the
  registry's ``case_model``.
- ``solve.py``: ``solve_point`` (one validated case to a PointResult: the amplitudes at a frequency or
  over a band, and the validity warnings); the registry's ``solve_point``.
- ``plot.py``: ``plot_run`` (the head amplitudes against frequency or a scanned parameter, read from the
  run's tables); the registry's ``plot``.

The printed lines are the registry's default (the shown keys); there is no describe.py.
"""
