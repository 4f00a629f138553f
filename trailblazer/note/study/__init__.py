"""Reconstruction study (issue 13): which reading of the note's lost inputs reproduces it.

- :mod:`~trailblazer.note.study.register`: the register ``data/reconstruction.csv`` as a
  parameter space (readings, ranges, the primary reading)
- :mod:`~trailblazer.note.study.afterbody`: antenna geometry of each reading of the boundary
  angle and its afterbody numbers (panel theory)
- :mod:`~trailblazer.note.study.trajectories`: the reentry runs of one point
- :mod:`~trailblazer.note.study.batch`: many runs at once (:mod:`trailblazer.motion.batch`:
  the engine's equations in non-rolling axes, fixed-step RK4, vectorised over runs)
- :mod:`~trailblazer.note.study.outputs`: the stated numbers of one run
- :mod:`~trailblazer.note.study.statements`: the note's statements the study tests
  (``data/study_statements.csv``) and their claims
- :mod:`~trailblazer.note.study.runner`: batches on joblib or Dask, cached, with progress
- :mod:`~trailblazer.note.study.design`: one-at-a-time, Morris, factorial and Sobol designs
- :mod:`~trailblazer.note.study.analysis`: sensitivities, the feasible set, the summary
- :mod:`~trailblazer.note.study.execute`: a whole study in two phases
- :mod:`~trailblazer.note.study.tables`: the chapter's tables
- :mod:`~trailblazer.note.study.command`: ``python -m trailblazer study``
"""
