"""Drawing the motion study's figures of notebook 08: Figs. 9, 10 and 11 of the note.

:func:`draw_aero_lines` draws Fig. 10 (the straight-line aerodynamics fed to the engine),
:func:`draw_precession_cone` Fig. 9 (the initial coning in the pitch plane) and
:func:`draw_envelope_figure` one panel of Fig. 11 (total-yaw envelope and dynamic pressure
against altitude). Each returns the figure (and, where the points are computed while drawing,
the data behind it); saving them with caption and data is the notebook's
:func:`trailblazer.publish.export.save_figure`.

matplotlib is imported inside the functions, so importing this module costs nothing.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from trailblazer.note.study.outputs import EVALUATION_ALTITUDE_FT

__all__ = ["AERO_PANELS", "aero_line_rows", "draw_aero_lines", "draw_precession_cone",
           "draw_envelope_figure"]

#: The three panels of Fig. 10: table key, y label, panel title.
AERO_PANELS = (("CA", "$C_A$", "(a) Axial-force coefficient"),
               ("CN", "$C_N$", "(b) Normal-force coefficient"),
               ("xcp_over_diameter", "$x_{cp}/d$, from the nose", "(c) Centre of pressure"))


def aero_line_rows(lines: dict, theory: dict) -> pd.DataFrame:
    """The data of Fig. 10: one row per model and breakpoint.

    Parameters
    ----------
    lines, theory : dict
        model -> the straight-line table fed to the engine
        (:func:`trailblazer.note.reentry.line_aero_table`) and the panel theory it was made
        from, each with ``alpha_deg``, ``CA``, ``CN`` and ``xcp_over_diameter`` arrays on the
        same breakpoints.

    Returns
    -------
    pandas.DataFrame
        Columns ``model, alpha_deg, CA, CN, CN_theory, xcp_over_diameter``.
    """
    rows = []
    for m in lines:
        a = lines[m]["alpha_deg"]
        rows += [{"model": m, "alpha_deg": a[i], "CA": lines[m]["CA"][i],
                  "CN": lines[m]["CN"][i], "CN_theory": theory[m]["CN"][i],
                  "xcp_over_diameter": lines[m]["xcp_over_diameter"][i]} for i in range(a.size)]
    return pd.DataFrame(rows)


def draw_aero_lines(lines: dict, theory: dict, labels: dict, *, styles: dict, note: str,
                    title: str):
    """Fig. 10: CA, CN and centre of pressure fed to the engine, 0-30 deg, one panel each.

    Parameters
    ----------
    lines, theory : dict
        As for :func:`aero_line_rows`; the theory's CN is drawn in grey beside the reduced one.
    labels : dict
        model -> its name in the legend.
    styles : dict
        model -> line style (``"-"``, ``"--"``), in drawing order.
    note : str
        Text under the legend (the fourth panel holds the legend).
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(8, 7.2))
    for m, style in styles.items():
        a = lines[m]["alpha_deg"]
        for ax, (key, _, _) in zip(axes.flat, AERO_PANELS, strict=False):
            ax.plot(a, lines[m][key], "k" + style, marker=".",
                    label=labels[m] + ": fed to the engine")
            if key == "CN":
                ax.plot(a, theory[m]["CN"], style, color="0.6", lw=1,
                        label=labels[m] + ": theory as is")
    for ax, (_, ylabel, panel_title) in zip(axes.flat, AERO_PANELS, strict=False):
        ax.set_xlim(0, 30)
        ax.set_xticks([0, 10, 20, 30])
        ax.set_xlabel(r"$\alpha$, deg")
        ax.set_ylabel(ylabel)
        ax.set_title(panel_title, fontsize=9, loc="left")
        ax.grid(alpha=0.3)
    key_ax = axes[1, 1]
    key_ax.axis("off")
    key_ax.legend(*axes[0, 1].get_legend_handles_labels(), loc="upper left", fontsize=8,
                  frameon=False)
    key_ax.text(0.0, 0.25, note, fontsize=8, color="0.3", transform=key_ax.transAxes, va="top")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def _unit(v):
    return v / np.linalg.norm(v)


def draw_precession_cone(cone: dict, *, title: str, suptitle: str):
    """Fig. 9: body axis, velocity, angular momentum and the precession cone in the pitch plane.

    Parameters
    ----------
    cone : dict
        :func:`trailblazer.note.reentry.precession_cone` of the initial state: unit vectors
        ``up``, ``velocity``, ``body_axis``, ``momentum`` and ``cone_half_angle_deg``.
    title, suptitle : str
        Title of the axes and of the figure.

    Returns
    -------
    fig : matplotlib.figure.Figure
    data : pandas.DataFrame
        The drawn points: ``item, horizontal, vertical`` (each vector's tip, and every tenth
        point of the cone's drawn ring), unit-vector components.

    Notes
    -----
    x is the local horizontal in the pitch plane (the direction of flight), y the local
    vertical (up). The cone is the path of the axis tip about the angular momentum; its
    out-of-plane part is drawn obliquely, along (1, 1)/sqrt(2) scaled by 0.7.
    """
    import matplotlib.pyplot as plt

    up = cone["up"]
    north = _unit(np.cross(np.cross(up, cone["velocity"]), up))

    def planar(v):
        return np.array([v @ north, v @ up])

    fig, ax = plt.subplots(figsize=(6, 6))
    origin = np.zeros(2)
    vectors = {"body axis": (cone["body_axis"], "k", (0.03, 0.03)),
               "velocity": (cone["velocity"], "C0", (-0.12, -0.07)),
               "angular momentum\n(centre of precession cone)": (cone["momentum"], "C3",
                                                                 (0.05, -0.09))}
    rows = []
    for label, (vec, color, offset) in vectors.items():
        p = planar(vec)
        ax.annotate("", xy=p, xytext=origin, arrowprops=dict(arrowstyle="->", color=color, lw=2))
        ax.text(p[0] + offset[0], p[1] + offset[1], label, color=color, fontsize=9)
        rows.append({"item": label, "horizontal": p[0], "vertical": p[1]})
    # the cone: the axis sweeps a circle about the momentum; its projection on the plane
    h = cone["momentum"]
    e1 = _unit(np.cross(h, np.cross(cone["body_axis"], h)))
    e2 = np.cross(h, e1)
    phi = np.linspace(0, 2 * np.pi, 181)
    half = math.radians(cone["cone_half_angle_deg"])
    tips = [math.cos(half) * h + math.sin(half) * (math.cos(f) * e1 + math.sin(f) * e2)
            for f in phi]
    ring = np.array([planar(t) for t in tips])
    normal = np.cross(north, up)
    ring = ring + 0.7 * np.outer([t @ normal for t in tips], [1, 1]) / math.sqrt(2)
    ax.plot(ring[:, 0], ring[:, 1], "C3:", label="precession cone (path of the axis tip)")
    for sign in (-1, 1):
        g = math.cos(half) * h + sign * math.sin(half) * e1
        ax.plot([0, planar(g)[0]], [0, planar(g)[1]], "C3", lw=0.6,
                label="cone generators in the pitch plane" if sign < 0 else None)
    for x, y in ring[::10]:
        rows.append({"item": "cone", "horizontal": x, "vertical": y})
    ax.plot([0, 0], [-1.1, 0.3], color="0.5", lw=1)
    ax.text(0.02, 0.25, "radial line from the Earth's centre (local vertical)", fontsize=8,
            color="0.4")
    ax.set_aspect("equal")
    ax.set_xlim(-0.1, 1.0)
    ax.set_ylim(-1.1, 0.3)
    ax.set_xlabel("local horizontal (direction of flight)")
    ax.set_ylabel("local vertical (up)")
    ax.set_title(title, fontsize=9)
    fig.suptitle(suptitle, fontsize=10)
    ax.legend(loc="upper right", bbox_to_anchor=(1.0, 0.86), fontsize=8)
    return fig, pd.DataFrame(rows)


def draw_envelope_figure(data: pd.DataFrame, case_styles: dict, case_labels: dict, *,
                         floor_ft: float, floor_text: str, boundary_deg: float,
                         q_axis_max_lbf_ft2: float, title: str):
    """One panel of Fig. 11: total-yaw envelopes of the runs and q against altitude.

    Parameters
    ----------
    data : pandas.DataFrame
        :func:`trailblazer.note.reentry.envelope_figure_rows` of the model's runs: ``case,
        quantity, altitude_ft, value``.
    case_styles, case_labels : dict
        case -> line style, and -> its name in the legend (e.g. its Cmq).
    floor_ft : float
        Where the runs end, ft (a dotted green line).
    floor_text : str
        That altitude as the text writes it.
    boundary_deg : float
        The note's physical boundary angle, deg (a grey vertical line).
    q_axis_max_lbf_ft2 : float
        Right end of the dynamic-pressure axis (top), lb/ft^2; ticks every 2000.
    title : str
        Title above the axes.

    Returns
    -------
    matplotlib.figure.Figure
        Envelope maxima in black, minima in blue, the angle where it no longer oscillates in
        thin grey; q in red dash-dots on the top axis; altitude 0-240 000 ft.
    """
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 9.0))
    top = ax.twiny()
    for case, ls in case_styles.items():
        label = case_labels[case]
        for side, color in (("max", "k"), ("min", "C0")):
            s = data[(data.case == case) & (data.quantity == f"{side}_total_yaw_deg")]
            ax.plot(s.value, s.altitude_ft, color + ls, label=f"{side} total yaw, {label}")
        s = data[(data.case == case) & (data.quantity == "total_yaw_no_oscillation_deg")]
        ax.plot(s.value, s.altitude_ft, ls, color="0.5", lw=0.9,
                label=f"total yaw, no oscillation left, {label}")
    q = data[data.quantity == "dynamic_pressure_lbf_ft2"]
    top.plot(q.value, q.altitude_ft, "C3-.", label="dynamic pressure (Cmq of Table I)")
    ax.axhline(floor_ft, color="C2", ls=":", lw=1.2, label=f"end of the runs, {floor_text} ft")
    ax.axhline(EVALUATION_ALTITUDE_FT, color="0.8", lw=0.8)
    ax.text(19.6, EVALUATION_ALTITUDE_FT + 2e3, f"{EVALUATION_ALTITUDE_FT:,.0f} ft (p. 9)"
            .replace(",", " "), fontsize=7, color="0.4", ha="right")
    ax.text(19.6, floor_ft + 2e3, f"runs end {floor_text} ft above the ground", fontsize=7,
            color="C2", ha="right")
    ax.axvline(boundary_deg, color="0.6", lw=0.8)
    ax.text(boundary_deg - 0.2, 1.4e5, f"physical boundary {boundary_deg:g} deg", rotation=90,
            fontsize=7, ha="right", color="0.4")
    ax.set_xlim(0, 20)
    ax.set_xticks(range(0, 21, 4))
    ax.set_ylim(0, 24e4)
    ax.set_yticks(np.arange(0, 24.1e4, 4e4))
    ax.yaxis.set_major_formatter(lambda v, _: f"{v / 1e4:g}")
    top.set_xlim(0, q_axis_max_lbf_ft2)
    top.set_xticks(range(0, int(q_axis_max_lbf_ft2) + 1, 2000))
    top.xaxis.set_major_formatter(lambda v, _: f"{v / 1e3:g}")
    ax.set_xlabel(r"Total yaw angle, $\eta$, deg")
    top.set_xlabel(r"Dynamic pressure, q, lb/sq ft ($\times 10^3$)", color="C3")
    ax.set_ylabel(r"Altitude, ft ($\times 10^4$)")
    ax.grid(alpha=0.3)
    handles = [h for a in (ax, top) for h in a.get_legend_handles_labels()[0]]
    fig.legend(handles, [h.get_label() for h in handles], loc="lower center", ncol=2,
               fontsize=7, frameon=False)
    fig.subplots_adjust(bottom=0.15, top=0.84)
    ax.set_title(title, fontsize=9, pad=32)
    return fig
