"""afms beam1d: the 1D beam swimmer (Chapter 3, Appendix A).

The folder (the registry names its public face; nothing is imported here, so importing the package is cheap):

- ``case.py``: ``Beam1DCase``, the schema of a beam1d case file (and MAX_MODES); the registry's ``case_model``.
- ``solve.py``: ``solve_point`` (one validated case to a PointResult: summary and tables) and
  ``case_label``; its docstring states the model's scaling (Eq 3.23-3.24). The registry's ``solve_point``.
- ``problem.py``: ``Drive``, ``BeamProblem``, ``build_problem``, ``ModalBasis``, ``natural_frequencies``:
  the dimensionless problem of a case and its cantilever modes.
- ``response.py``: ``beat`` (xi_hat by the modal, exact or Cauchy-Euler route), ``response`` (the
  period averages of Eq 3.30-3.35 at each frequency), ``judged_quantity``, ``relative_change``,
  ``headline_figures``.
- ``resolution.py``: ``choose_resolution`` (modes and quadrature for numerics.rtol),
  ``convergence_report``, ``convergence_warnings`` and the mode-count rules.
- ``validity.py``: the model's validity bounds (SLOPE_BOUND ...), ``validity_warnings``, ``material_warnings``.
- ``peaks.py``: ``locate_peaks``, the resonance peaks of a band independently of its grid.
- ``transient.py``: ``integrate``, the transient from rest (Sec 3.5).
- ``block.py``: ``plan_block`` and ``solve_block``, many uniform points given by their groups at once
  (the sweep's fast route); the registry's ``plan_block`` and ``solve_block``.
- ``plot.py``: ``plot_run`` (reads the run's tables); ``describe.py``: ``describe`` (the printed lines).
"""
