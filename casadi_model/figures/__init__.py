"""Figures of the study kinds: one module per kind (``figures/<kind>.py``).

Each module's plot functions take numbers (never a study) and return a
:class:`matplotlib.figure.Figure`, drawn into ``ax`` when given; the shared pieces (new
figures, rpm axes, deterministic saving, the paper's line styles) are
:mod:`casadi_model.plotting`. Nothing here is written to disk:
:meth:`casadi_model.results.StudyResult.save` saves the figures a runner returns.
"""
