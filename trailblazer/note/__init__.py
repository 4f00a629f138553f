"""NASA TN D-2786 itself: its facts, its two bodies, its studies and the scorecard.

Everything that knows the note lives here; the general layers below (``flow``, ``atmosphere``,
``geometry``, ``aero``, ``motion``) never import it.

- :mod:`~trailblazer.note.data`: the note's facts in ``data/``, with provenance, validated on load
- :mod:`~trailblazer.note.digitised`: digitised curve files (none survive for Figs. 5-8)
- :mod:`~trailblazer.note.bodies`: models 1 and 2, nozzle, antenna, moment centres
- :mod:`~trailblazer.note.fig4`: the schlieren programme of Fig. 4
- :mod:`~trailblazer.note.law_study`: how far other pressure laws move the theory toward the
  note's stated trends (notebook 07c)
- :mod:`~trailblazer.note.panel_study`: the panel method's convergence study (notebook 07b)
- :mod:`~trailblazer.note.plots`: drawing Figs. 5-8 and the panel-convergence figures
  (notebooks 07, 07b)
- :mod:`~trailblazer.note.reentry`: the motion study of pp. 8-9 (Table I, Figs. 9-11)
- :mod:`~trailblazer.note.motion_plots`: drawing Figs. 9-11 (notebook 08)
- :mod:`~trailblazer.note.flight`: flight conditions along a reentry run (ARDC 1959)
- :mod:`~trailblazer.note.claims`: the register of the note's statements and the scorecard
"""
