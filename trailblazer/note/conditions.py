"""The note's test media and the angles it quotes, loaded from ``data/`` with provenance.

The note tested in air at Mach 6.8 (Langley 11-inch hypersonic tunnel) and in helium at Mach
21.2 (Langley 22-inch helium tunnel) (p. 4), and computed its Newtonian theory for a ratio
of specific heats of 1.4 (p. 5). Code and notebooks take these numbers from here, never as
literals: ``data/test_conditions.csv`` holds each with its page, OCR tokens and confidence.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from trailblazer import units
from trailblazer.flow import reference_viscosity, transport, tunnel
from trailblazer.note.data import DataFileError, load_values
from trailblazer.validate import check_choice

__all__ = ["MEDIA", "Medium", "medium", "condition", "physical_boundary_angle_deg",
           "cn_slope_below_theory", "cn_slope_factor", "cn_peak_statement", "ca_order_alpha_deg",
           "tunnel_results"]

MEDIA = ("air", "helium")


@dataclass(frozen=True)
class Medium:
    """One test medium of the note.

    Attributes
    ----------
    name : str
        ``"air"`` or ``"helium"``.
    mach : float
        Nominal free-stream Mach number (p. 4).
    mach_accuracy : float
        Stated accuracy of the Mach number, +/- (p. 4).
    gamma : float
        Ratio of specific heats used for this medium's theory (air 1.4, p. 5; helium 5/3,
        assumed: a monatomic perfect gas).
    alpha_max_deg : float
        Largest angle of attack tested, deg (180 in air, 56 in helium).
    """

    name: str
    mach: float
    mach_accuracy: float
    gamma: float
    alpha_max_deg: float


@functools.cache
def _values() -> dict:
    return load_values("test_conditions")


def condition(key: str) -> float:
    """One value of ``data/test_conditions.csv`` by key, e.g. ``"flow_turn.frozen"``."""
    values = _values()
    if key not in values:
        raise DataFileError(f"test_conditions.csv: no row with key {key!r}")
    return values[key]


def medium(name: str) -> Medium:
    """The test medium ``"air"`` or ``"helium"`` of the note (p. 4), from ``data/``."""
    check_choice("medium", name, MEDIA)
    return Medium(name, condition(f"{name}.mach"), condition(f"{name}.mach_accuracy"),
                  condition(f"{name}.gamma"), condition(f"{name}.alpha_max"))


def physical_boundary_angle_deg() -> float:
    """The note's physical boundary angle of model 1 with nozzle and antenna, deg (pp. 1, 5, 10)."""
    return condition("physical_boundary_angle")


@functools.cache
def _statements() -> dict:
    return load_values("note_statements")


def cn_slope_below_theory(model: str) -> float:
    """Fraction by which the measured CN slope at alpha = 0 lies below theory (p. 7).

    About 0.50 for model 1 and 0.60 for model 2 (``data/note_statements.csv``).
    """
    check_choice("model", model, ("model1", "model2"))
    return _statements()[f"{model}.cn_slope_below_theory"]


def cn_slope_factor(model: str) -> float:
    """Measured over theoretical CN slope at alpha = 0, ``1 - cn_slope_below_theory`` (p. 7)."""
    return 1.0 - cn_slope_below_theory(model)


def cn_peak_statement(model: str) -> tuple[float, float, float]:
    """The note's words on maximum CN with the largest afterbody (p. 7), from ``data/``.

    Returns ``(alpha_body_deg, alpha_with_nozzle_antenna_deg, increase_percent)``: model 1
    75 -> 90 deg and +10 %, model 2 80 -> 85 deg and about +6 % (measured, air).
    """
    check_choice("model", model, ("model1", "model2"))
    s = _statements()
    return (s[f"{model}.cn_max_alpha_body_deg"], s[f"{model}.cn_max_alpha_nozzle_antenna_deg"],
            s[f"{model}.cn_max_increase_percent"])


def ca_order_alpha_deg(model: str) -> float:
    """Angle of attack at which the note orders the configurations by measured ``|CA|``, deg.

    180 deg for model 1 and 174 deg for model 2 (p. 7, claim C44; ``data/note_statements.csv``).
    """
    check_choice("model", model, ("model1", "model2"))
    return _statements()[f"{model}.ca_order_alpha_deg"]


def tunnel_results(name: str, stagnation: tunnel.TunnelCondition) -> dict:
    """The free stream of one test medium and its Reynolds number against the note's (p. 4).

    Parameters
    ----------
    name : {"air", "helium"}
        The test medium: its Mach-number accuracy (:func:`medium`), the note's Reynolds
        number per foot and its viscosity laws (:data:`trailblazer.flow.transport.AIR_LAWS`
        or ``HELIUM_LAWS``; the first is the default of
        :func:`trailblazer.flow.tunnel.free_stream`).
    stagnation : trailblazer.flow.tunnel.TunnelCondition
        The tunnel's Mach number and stagnation state (the note's, with the helium
        stagnation temperature as read in ``data/test_conditions.csv``).

    Returns
    -------
    dict
        ``reynolds_per_ft`` (1/ft, default viscosity law) and its
        ``reynolds_difference_percent_vs_note``; ``reynolds_per_ft_mach_band`` at the Mach
        number minus and plus its stated accuracy, also ``_by_viscosity_law``;
        ``reynolds_per_ft_by_viscosity_law``; with the modern reference viscosity
        (:mod:`trailblazer.flow.reference_viscosity`) ``reynolds_per_ft_reference_viscosity``,
        ``reference_viscosity_Pa_s`` and ``reference_viscosity_source``;
        ``static_temperature_K``, ``static_pressure_Pa`` and ``velocity_ft_s``.
    """
    check_choice("medium", name, MEDIA)
    if stagnation.gas.name != name:
        raise ValueError(f"tunnel_results: medium {name!r} but the stagnation state is of "
                         f"{stagnation.gas.name!r}; give the condition of the same gas")
    laws = transport.AIR_LAWS if name == "air" else transport.HELIUM_LAWS
    accuracy = medium(name).mach_accuracy
    band = [stagnation.mach - accuracy, stagnation.mach + accuracy]
    note_reynolds = condition(f"{name}.reynolds_per_ft")
    fs = tunnel.free_stream(stagnation)
    return {
        "reynolds_per_ft": fs.reynolds_per_ft,
        "reynolds_difference_percent_vs_note": 100.0 * (fs.reynolds_per_ft / note_reynolds
                                                        - 1.0),
        "reynolds_per_ft_mach_band": list(tunnel.reynolds_per_ft(stagnation, mach=band)),
        "reynolds_per_ft_mach_band_by_viscosity_law": {
            law: list(tunnel.reynolds_per_ft(stagnation, law, mach=band)) for law in laws},
        "reynolds_per_ft_by_viscosity_law": {
            law: tunnel.free_stream(stagnation, law).reynolds_per_ft for law in laws},
        "reynolds_per_ft_reference_viscosity":
            reference_viscosity.reference_reynolds_per_ft(name, fs),
        "reference_viscosity_Pa_s": reference_viscosity.reference_viscosity(
            name, fs.static_temperature_K, fs.static_pressure_Pa),
        "reference_viscosity_source": reference_viscosity.REFERENCE_SOURCES[name],
        "static_temperature_K": fs.static_temperature_K,
        "static_pressure_Pa": fs.static_pressure_Pa,
        "velocity_ft_s": fs.velocity_m_s / units.FT,
    }
