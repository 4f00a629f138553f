"""Six-degree-of-freedom flight engine, verified on NESC check-cases 1-9 and closed forms.

Generic: it knows no particular vehicle; it imports only :mod:`trailblazer.atmosphere`,
:mod:`trailblazer.units` and :mod:`trailblazer.validate`. One idea per module:

- :mod:`~trailblazer.motion.rigidbody`: quaternions, direction cosines, Euler's equations
- :mod:`~trailblazer.motion.planet`: WGS-84 + J2 rotating Earth; spherical inverse-square
  Earth of NASA TN D-641 (the note's ref. 16); the NESC round Earths; any planet of
  explicit constants
- :mod:`~trailblazer.motion.wind`: constant wind and linear wind shear
- :mod:`~trailblazer.motion.aero`: NESC brick damping, drag along the air velocity (CD or
  CD(Mach)), axisymmetric CA/CN/x_cp tables + Cmq
- :mod:`~trailblazer.motion.kernels`: the one compiled right-hand side of every model
- :mod:`~trailblazer.motion.integrate`: equations of motion, ``solve_ivp``, events, guards
- :mod:`~trailblazer.motion.batch`: many reentries at once, fixed-step RK4 in non-rolling
  axes (:mod:`~trailblazer.motion.batch_kernels`), for the reconstruction study
- :mod:`~trailblazer.motion.outputs`: NESC-named time histories
- :mod:`~trailblazer.motion.scenario`: TOML scenario files and the ``simulate`` command
- :mod:`~trailblazer.motion.scenario_environment`: the [planet], [atmosphere], [wind] and
  drag tables of a scenario
- :mod:`~trailblazer.motion.envelope`: max/min total-yaw envelopes

The atmospheres it samples (US 1976, ARDC 1959, exponential, vacuum) live in
:mod:`trailblazer.atmosphere.tabulated`.
"""
