"""Body files to coefficient tables: the ``aero`` command, for any body, not only the note's.

- :mod:`~trailblazer.aerotable.bodyfile`: the body file (TOML): pieces of a body of
  revolution or a closed mesh, flow, law set, angles, reference; checked key by key
- :mod:`~trailblazer.aerotable.meshfile`: STL/OBJ/PLY meshes, checked closed and outward
- :mod:`~trailblazer.aerotable.table`: the coefficient table (exact shadow and panel with its
  error estimate, or a mesh's six coefficients) and its CSV with a header
- :mod:`~trailblazer.aerotable.scenario_aero`: the ``[aero]`` table of a 6-DOF scenario
- :mod:`~trailblazer.aerotable.command`: ``python -m trailblazer aero``

This package knows nothing of the note: it uses the general layers (geometry, aero, the
engine's scenario files) only.
"""
