"""The note's two Trailblazer II bodies and their afterbodies, built from ``data/``.

Both bodies are spherically blunted 9-deg half-angle cones with a flat base and the same base
diameter; the bluntness ratio (nose radius / base radius) is 0.660 for model 1 and 0.324 for
model 2 (p. 4). Two afterbodies were tested (Fig. 3, p. 4): a scale rocket-exhaust nozzle and
a flared-skirt antenna encircling it.

What is read, decoded and assumed is recorded in ``data/models.csv``,
``data/afterbodies.csv``, ``data/table1.csv`` and the register of readings
``data/reconstruction.csv``: the full-scale base diameter and every afterbody dimension are
assumptions (the note's figures are lost); see the book page "Assumptions and
reconstruction". The antenna's lip radius and the reading of the 19.8-deg boundary angle are
the register's primary readings, the only place they are chosen, and the skirt length
follows from them (:func:`antenna`). The files are read on first use, not at import.
Full-scale lengths are in ft, model-scale lengths in inches.
"""

from __future__ import annotations

import functools
from contextlib import contextmanager

from trailblazer.geometry.mesh import TriMesh, revolve
from trailblazer.geometry.shapes import (
    Configuration,
    FlaredSkirt,
    Nozzle,
    SphereCone,
    skirt_length_for_boundary_angle,
)
from trailblazer.note.conditions import physical_boundary_angle_deg
from trailblazer.note.data import DataFileError, load_value_rows, load_values
from trailblazer.validate import check_choice, check_greater, check_open_interval

__all__ = [
    "MODELS",
    "CONFIGURATIONS",
    "CONFIGURATION_WORDS",
    "SCALES",  # noqa: F822 (module __getattr__)
    "MODEL1",  # noqa: F822 (module __getattr__)
    "MODEL2",  # noqa: F822 (module __getattr__)
    "NOZZLE",  # noqa: F822 (module __getattr__)
    "ANTENNA",  # noqa: F822 (module __getattr__)
    "FULL_SCALE_BASE_DIAMETER_FT",  # noqa: F822 (module __getattr__)
    "BOUNDARY_READINGS",
    "antenna",
    "body",
    "configuration",
    "configuration_mesh",
    "moment_center_x",
    "moment_center_body_diameters",
    "implied_full_scale_diameter_in",
    "full_scale_geometry",
    "AFTERBODY_KEYS",
    "afterbody_rows",
]

MODELS = ("model1", "model2")
CONFIGURATIONS = ("body", "nozzle", "nozzle_antenna")
#: Each configuration in words, as panel titles, captions and the ``|CA|`` orderings name it.
CONFIGURATION_WORDS = {"body": "body alone", "nozzle": "with nozzle",
                       "nozzle_antenna": "with nozzle and antenna"}
# ``SCALES``, read on first access (``__getattr__``): ``"full"`` and the two wind-tunnel
# model scales as the note prints them (p. 4, rear sting and side/nose sting), e.g.
# ``body(model, SCALES[1])``.

#: Readings of the 19.8-deg boundary angle (``boundary_reading`` of the register).
BOUNDARY_READINGS = ("axis", "cone")

_LAZY = ("MODEL1", "MODEL2", "NOZZLE", "ANTENNA", "FULL_SCALE_BASE_DIAMETER_FT")


@functools.cache
def _models() -> dict:
    return load_values("models")


@functools.cache
def _table1() -> dict:
    return load_values("table1")


#: The keys of ``data/afterbodies.csv`` that set the afterbody geometry.
AFTERBODY_KEYS = ("nozzle.root_radius_over_base_radius", "nozzle.exit_radius_over_base_radius",
                  "nozzle.length_over_base_diameter", "antenna.root_radius_over_base_radius",
                  "antenna.lip_radius_over_base_radius", "antenna.length_over_base_diameter",
                  "antenna.wall_thickness_over_base_diameter")


@contextmanager
def afterbody_rows():
    """Turn a geometry error of the afterbodies into one naming ``data/afterbodies.csv``.

    Each value may be in its range alone while together they make no shape (a wall so thick
    that the antenna's inner radius falls inside the nozzle); the geometry then refuses it
    without knowing the file. Inside this block such a ValueError becomes a DataFileError
    naming the file, and the line and ``value`` column of every afterbody key.
    """
    try:
        yield
    except DataFileError:
        raise
    except ValueError as exc:
        rows = {row["key"]: row for row in load_value_rows("afterbodies")}
        where = "; ".join(f"{key} = {rows[key]['value']:g} (line {rows[key]['_line']}, "
                          "column value)" for key in AFTERBODY_KEYS if key in rows)
        raise DataFileError(f"afterbodies.csv: the afterbody values make no geometry: {exc}."
                            f" The values read: {where}") from None


@functools.cache
def _instances() -> dict:
    """The data-built singletons of :data:`_LAZY`, made on first use."""
    m = load_values("models")
    after = load_values("afterbodies")
    diameter_ft = m["full_scale_base_diameter_in"] / 12.0
    with afterbody_rows():
        return _make_instances(m, after, diameter_ft)


def _make_instances(m, after, diameter_ft) -> dict:
    return {
        # Full-scale base diameter, ft (assumed, data/models.csv: full_scale_base_diameter_in).
        "FULL_SCALE_BASE_DIAMETER_FT": diameter_ft,
        "MODEL1": SphereCone(m["model1.half_angle_deg"], m["model1.bluntness"], diameter_ft),
        "MODEL2": SphereCone(m["model2.half_angle_deg"], m["model2.bluntness"], diameter_ft),
        "NOZZLE": Nozzle(after["nozzle.root_radius_over_base_radius"],
                         after["nozzle.exit_radius_over_base_radius"],
                         after["nozzle.length_over_base_diameter"]),
        "ANTENNA": antenna(),
    }


def _primary(parameter: str):
    # the register is the one place a primary reading is chosen
    from trailblazer.note.study.register import primary_point
    return primary_point()[parameter]


def primary_lip_radius_over_base_radius() -> float:
    """The antenna lip radius / R of the register's primary ``lip_radius`` reading."""
    from trailblazer.note.study.register import reading_value
    return reading_value("lip_radius", _primary("lip_radius"))


def antenna(reading: str | None = None,
            lip_radius_over_base_radius: float | None = None) -> FlaredSkirt:
    """The flared-skirt antenna under a reading of the 19.8-deg boundary angle.

    Skirt length l / D = (1 - r_lip / R) / (2 tan(beta)) with beta = 19.8 deg under the
    ``axis`` reading (19.8 deg is the angle of attack at which a free-stream line grazing the
    base shoulder reaches the lip: pp. 1, 6, 8) and beta = 19.8 - 9.0 deg under the ``cone``
    reading (a flow turn measured from the cone surface, p. 5). Root radius and wall
    thickness are the assumed values of ``data/afterbodies.csv``.

    Parameters
    ----------
    reading : {"axis", "cone"}, optional
        Default: the register's primary ``boundary_reading``.
    lip_radius_over_base_radius : float, optional
        r_lip / R in (0, 1). Default: the register's primary ``lip_radius``.
    """
    reading = _primary("boundary_reading") if reading is None else reading
    check_choice("reading", reading, BOUNDARY_READINGS)
    lip = (primary_lip_radius_over_base_radius() if lip_radius_over_base_radius is None
           else lip_radius_over_base_radius)
    lip = check_open_interval("lip_radius_over_base_radius", lip, 0, 1)
    after = load_values("afterbodies")
    half_angle = _models()["model1.half_angle_deg"] if reading == "cone" else 0.0
    length = skirt_length_for_boundary_angle(physical_boundary_angle_deg(), half_angle, lip)
    return FlaredSkirt(after["antenna.root_radius_over_base_radius"], float(lip), length,
                       after["antenna.wall_thickness_over_base_diameter"])


def __getattr__(name):
    # MODEL1, MODEL2, NOZZLE, ANTENNA, FULL_SCALE_BASE_DIAMETER_FT and SCALES are read from
    # data/ on first access (PEP 562), so importing this module reads no file.
    if name in _LAZY:
        return _instances()[name]
    if name == "SCALES":
        return ("full", *_model_scales())
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _model_scales() -> dict:
    """The wind-tunnel model scales (p. 4) by name, rear sting first, then side/nose sting.

    A scale's name is its value as the note prints it (``data/models.csv``), so the scale
    of :func:`body` and of the figure data reads as in the note.
    """
    m = _models()
    return {f"{m[key]:g}": m[key] for key in ("scale.rear_sting", "scale.side_and_nose_sting")}


def _scale_factor(scale: str) -> float:
    """Model scale of the rear-sting or side/nose-sting models, by name (p. 4)."""
    return _model_scales()[scale]


def _reference(model: str) -> SphereCone:
    return _instances()["MODEL1" if model == "model1" else "MODEL2"]


def body(model: str, scale: str = "full", base_diameter_in: float | None = None) -> SphereCone:
    """The body of ``model`` at ``scale``: ft at full scale, inches at model scale.

    Parameters
    ----------
    model : {"model1", "model2"}
    scale : {"full", "0.117", "0.102"}
        Full scale (lengths in ft) or one of the wind-tunnel scales (p. 4; lengths in inches).
    base_diameter_in : float, optional
        Full-scale base diameter in inches; default the assumed value of ``data/models.csv``.
        Pass ``alternative_full_scale_base_diameter_in`` for the sensitivity study.
    """
    check_choice("model", model, MODELS)
    check_choice("scale", scale, ("full", *_model_scales()))
    d_in = _models()["full_scale_base_diameter_in"] if base_diameter_in is None else float(
        check_greater("base_diameter_in", base_diameter_in, 0.0))
    ref = _reference(model)
    if scale == "full":
        return ref.scaled(d_in / 12.0)
    factor = _scale_factor(scale)
    return ref.scaled(d_in * factor)


def configuration(model: str, configuration_name: str = "body", scale: str = "full",
                  base_diameter_in: float | None = None) -> Configuration:
    """One of the three tested configurations (Fig. 3) of ``model`` at ``scale``.

    ``configuration_name`` is ``"body"``, ``"nozzle"`` or ``"nozzle_antenna"``; the
    afterbodies are the assumed ones of ``data/afterbodies.csv``.
    """
    check_choice("configuration", configuration_name, CONFIGURATIONS)
    b = body(model, scale, base_diameter_in)
    nozzle = _instances()["NOZZLE"] if configuration_name != "body" else None
    antenna = _instances()["ANTENNA"] if configuration_name == "nozzle_antenna" else None
    with afterbody_rows():
        return Configuration(b, nozzle, antenna)


def moment_center_body_diameters(model: str) -> float:
    """Moment centre (c.g.) aft of the nose, body diameters (Table I: 0.662 and 1.252)."""
    check_choice("model", model, MODELS)
    return _table1()[f"{model}.cg_body_diameters"]


def moment_center_x(model: str, scale: str = "full", base_diameter_in: float | None = None):
    """Moment centre (c.g.) from the nose tip, in the unit of :func:`body` (ft at full scale).

    Table I gives 0.662 (model 1) and 1.252 (model 2) body diameters aft of the nose; the
    note takes the c.g. of Figs. 1 and 2 as the moment centre (p. 3).
    """
    b = body(model, scale, base_diameter_in)
    return moment_center_body_diameters(model) * b.base_diameter




def implied_full_scale_diameter_in(callout_in: float, model: str, scale: str, what: str) -> float:
    """Full-scale base diameter implied by reading a callout as a given model dimension.

    Parameters
    ----------
    callout_in : float
        The dimension printed in the figure, inches.
    model : {"model1", "model2"}
    scale : {"0.117", "0.102"}
    what : {"length", "base_diameter", "cg"}
        Which dimension the callout is taken to be (body length, base diameter, or the
        moment centre at the Table I c.g. in body diameters).
    """
    check_choice("model", model, MODELS)
    check_choice("scale", scale, tuple(_model_scales()))
    check_choice("what", what, ("length", "base_diameter", "cg"))
    callout_in = check_greater("callout_in", callout_in, 0.0)
    factor = _scale_factor(scale)
    ref = _reference(model)
    per_diameter = {"length": ref.length / ref.base_diameter, "base_diameter": 1.0,
                    "cg": moment_center_body_diameters(model)}[what]
    return callout_in / per_diameter / factor


def full_scale_geometry(model: str) -> dict:
    """Full-scale proportions, c.g. and base area of ``model``, at both base diameters.

    The base diameter is an assumption (``full_scale_base_diameter_in`` of
    ``data/models.csv``); the rival reading ``alternative_full_scale_base_diameter_in`` is
    given beside it for the sensitivity of notebook 02. The c.g. is Table I's, in body
    diameters aft of the nose (:func:`moment_center_body_diameters`).

    Parameters
    ----------
    model : {"model1", "model2"}

    Returns
    -------
    dict
        ``length_over_base_diameter``, ``nose_radius_over_base_radius``,
        ``tangency_x_over_base_diameter``, ``cg_over_length``, ``cg_over_diameter`` (1);
        ``length_ft``, ``cg_ft``, ``full_scale_base_diameter_ft`` (ft);
        ``full_scale_base_area_ft2`` (ft^2); ``cg_ft_alternative_diameter`` (ft) and
        ``full_scale_base_area_ft2_alternative_diameter`` (ft^2) at the rival diameter.
    """
    b = body(model)
    d_alt = _models()["alternative_full_scale_base_diameter_in"]
    return {
        "length_over_base_diameter": b.length / b.base_diameter,
        "nose_radius_over_base_radius": b.nose_radius / b.base_radius,
        "tangency_x_over_base_diameter": b.tangency_x / b.base_diameter,
        "length_ft": b.length,
        "cg_over_length": moment_center_x(model) / b.length,
        "cg_over_diameter": moment_center_body_diameters(model),
        "cg_ft": moment_center_x(model),
        "cg_ft_alternative_diameter": moment_center_x(model, base_diameter_in=d_alt),
        "full_scale_base_diameter_ft": b.base_diameter,
        "full_scale_base_area_ft2": b.base_area,
        "full_scale_base_area_ft2_alternative_diameter":
            body(model, base_diameter_in=d_alt).base_area,
    }


def configuration_mesh(model: str, configuration_name: str = "body", n_around: int = 96,
                       n_along: int = 48, scale: str = "full") -> TriMesh:
    """Closed mesh of one tested configuration (Fig. 3).

    Parameters
    ----------
    model : {"model1", "model2"}
    configuration_name : {"body", "nozzle", "nozzle_antenna"}
    n_around, n_along : int
        Resolution, see :func:`~trailblazer.geometry.mesh.revolve`.
    scale : {"full", "0.117", "0.102"}
        Full scale in ft, or a wind-tunnel scale in inches (p. 4).
    """
    return revolve(configuration(model, configuration_name, scale), n_around, n_along)
