"""Slots and return codes shared by the compiled integrator and its Python driver.

:mod:`~trailblazer.motion.dop853` (compiled) and :mod:`~trailblazer.motion.stepping` (the
Python around it) both read these; this module needs no compiler.
"""

# Slots of ``reals``.
(R_T, R_H_ABS, R_T_BOUND, R_RTOL, R_MAX_STEP, R_NEXT_REPORT, R_INTERVAL, R_MAX_RATE,
 R_FLOOR, R_TOP, R_T_EVENT, R_T_OLD, R_T_FAIL, R_H) = range(14)
N_REALS = 14
# Slots of ``ints``.
(I_STEPS, I_NFEV, I_EVAL, I_N_OUT, I_EVENT, I_RHS_STATUS, I_MAX_STEPS, I_HAS_FLOOR,
 I_HAS_TOP, I_DENSE, I_N_DENSE, I_PROGRESS_DUE) = range(12)
N_INTS = 12
#: What :func:`~trailblazer.motion.dop853.advance` returns.
FINISHED, EVENT, PROGRESS, STEP_TOO_SMALL, RHS_FAILED, STEP_BUDGET, DENSE_FULL = range(7)
#: The events, in the order of ``g``.
GROUND, RUNAWAY, FLOOR, TOP = range(4)
N_EVENTS = 4
N_STAGES, N_EXTENDED, N_POWER = 12, 16, 7
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
ERROR_EXPONENT = -1.0 / 8.0
