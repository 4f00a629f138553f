"""The study's afterbody task: the afterbody numbers of one antenna geometry, both models.

Kept apart from the rest of the study so that its import closure (what the cache key of a
geometry hashes, :mod:`trailblazer.publish.provenance`) holds only what it executes; the
lip radius arrives as a number, resolved from its reading by the calling process.
"""

from __future__ import annotations

from trailblazer.note.study import afterbody

__all__ = ["afterbody_task"]


def afterbody_task(reading: str, lip_radius_over_base_radius: float, mesh) -> dict:
    """``{model: afterbody and near-base outputs}`` of one geometry (see :mod:`.afterbody`).

    Parameters
    ----------
    reading : str
        Reading of the 19.8-deg boundary angle (``"axis"`` or ``"cone"``).
    lip_radius_over_base_radius : float
        Antenna lip radius over the base radius, (0, 1).
    mesh : tuple of int
        Panel mesh ``(n_around, n_along)``.
    """
    lip = float(lip_radius_over_base_radius)
    mesh = tuple(mesh)
    return {model: {**afterbody.afterbody_outputs(model, reading, lip, mesh=mesh),
                    **afterbody.near_base_outputs(model, reading, lip, mesh=mesh)}
            for model in ("model1", "model2")}
