"""The study's batch integrator, which lives in the engine: :mod:`trailblazer.motion.batch`."""

from trailblazer.motion.batch import (  # noqa: F401
    DEFAULT_STEP_S,
    SLOW_BELOW_FT,
    SLOW_STEP_S,
    STATUS,
    BatchCase,
    TrajectoryRecord,
    case_from_simulation,
    run_batch,
)

__all__ = ["BatchCase", "TrajectoryRecord", "case_from_simulation", "run_batch",
           "DEFAULT_STEP_S", "SLOW_BELOW_FT", "SLOW_STEP_S", "STATUS"]
