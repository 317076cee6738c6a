"""Seeing a run (ARCHITECTURE "Round two": ``report/``): ``simulate``'s timeline, plots,
landmarks and ``report.md``, and the net and trace pictures.

Modules: :mod:`~cli.report.simulate` (the run and its outputs), :mod:`~cli.report.timeline`
(``timeline.csv``), :mod:`~cli.report.landmarks` (SPEC section 5's landmarks),
:mod:`~cli.report.summary` (``report.md``), :mod:`~cli.report.plots` (the paper's Figures
8-12), :mod:`~cli.report.tracepic` (writing pictures atomically), :mod:`~cli.report.viewer`
(``viewer.html``, SPEC section 13) and :mod:`~cli.report.docs_images` (the pictures in
``docs/img``).
"""
