"""Drawing helpers for the note's figures: model drawings, renderings, Fig. 4, tornadoes.

The notebooks draw the computed counterparts of the note's lost figures; the drawing code
that is more than a few lines, or that two figures share, lives here so that each notebook
cell does one thing. The functions draw on a matplotlib axis or figure they are given, or
make one (:func:`fig4_plate`); matplotlib is imported inside them, so importing this module
does not load it. Each returns what it drew (the outline, the faces, the failed panels, the
bars), so a test can check that against the geometry. Lengths are those of the
objects drawn: inches for the wind-tunnel models of Figs. 1 and 2, ft for the full-scale
meshes of Fig. 3, body diameters for Fig. 4; the tornado diagrams of the reconstruction
study (notebook 11) are in each statement's unit.
"""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pandas as pd

from trailblazer.note import bodies, fig4

__all__ = ["NOTE_COLOR", "CALLOUT_READINGS", "dimension_line", "model_drawing", "MESH_TONES",
           "project", "view_limits", "render_mesh", "scale_bar", "FIG4_COLORS", "fig4_panel",
           "fig4_plate", "tornado_panel", "tornado_legend"]

#: Colour of the note's surviving callouts beside our computed dimensions (Figs. 1 and 2).
NOTE_COLOR = "purple"

#: Surviving callouts (``data/figure_callouts.csv``) drawn beside the computed dimension
#: they are read as; the reading is ours (notebook 02 tabulates the diameter each implies).
CALLOUT_READINGS = {"fig01a.c1531": "cg", "fig01c.c1327": "cg", "fig01c.c2692": "length",
                    "fig02a.c5221": "length", "fig02c.c1986": "base_diameter"}

#: Panel letter of each sting mount in Figs. 1 and 2: (a) rear, (b) side, (c) nose.
PANEL_LETTER = {"rear": "a", "side": "b", "nose": "c"}


def dimension_line(ax, p0, p1, text, offset=(0.0, 0.0), note=None, note_offset=(0.0, 0.0),
                   **kw):
    """Draw a dimension line with arrows from ``p0`` to ``p1``, labelled at its middle.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    p0, p1 : (float, float)
        Ends of the line, in data units (inches for the model drawings).
    text : str
        Our computed value, written at the middle of the line plus ``offset``.
    note : float, optional
        The note's surviving callout read as this dimension, written in :data:`NOTE_COLOR`
        at ``note_offset`` from the label (three decimals, as the drawings print them).
    **kw
        Passed to both texts (e.g. ``rotation``).

    Returns
    -------
    (float, float)
        Where the label is written, data units.
    """
    ax.annotate("", p0, p1, arrowprops=dict(arrowstyle="<->", lw=0.7, color="0.2"))
    mid = (0.5 * (p0[0] + p1[0]) + offset[0], 0.5 * (p0[1] + p1[1]) + offset[1])
    ax.text(*mid, text, ha="center", va="center", fontsize=7,
            bbox=dict(fc="white", ec="none", pad=0.5), **kw)
    if note is not None:
        ax.text(mid[0] + note_offset[0], mid[1] + note_offset[1], f"note: {note:.3f}",
                ha="center", va="center", fontsize=6.5, color=NOTE_COLOR, style="italic",
                bbox=dict(fc="white", ec="none", pad=0.3), **kw)
    return mid


#: The callout of model 2's nose-sting angle to the nose centre line (Fig. 2(c)).
NOSE_STING_ANGLE_KEY = "fig02c.angle_9deg"


def _draw_sting(ax, model, mount, length, big_r, xcg, w, nose_angle_deg=0.0):
    """The schematic sting of one mount (their dimensions are lost), the nose sting at
    ``nose_angle_deg`` to the nose centre line; returns where the base diameter is
    dimensioned, inches from the nose tip."""
    import matplotlib.pyplot as plt

    sting = dict(fc="0.6", ec="k", lw=0.6, zorder=3)
    if mount == "rear":
        ax.add_patch(plt.Rectangle((length, -w), 0.45 * length, 2 * w, **sting))
        ax.text(1.25 * length, -w - 0.08 * big_r, "sting", fontsize=6, ha="center", va="top")
        return 1.55 * length  # beyond the sting's end, so the sting crosses nothing
    if mount == "side":
        ax.add_patch(plt.Rectangle((xcg - w, -1.6 * big_r), 2 * w, 1.6 * big_r - 0.3 * big_r,
                                   **sting))
        ax.text(xcg + 1.3 * w, -1.5 * big_r, "sting", fontsize=6, va="center")
        return 1.08 * length
    tilt = np.radians(nose_angle_deg)
    ell = 0.55 * length
    cx, cy = -ell * np.cos(tilt), -ell * np.sin(tilt)
    ax.add_patch(plt.Polygon([(0, -w), (0, w), (cx - w * np.sin(tilt), cy + w),
                              (cx, cy - w)], closed=True, **sting))
    # Fig. 1(c)/2(c): "portion of body removed to provide clearance for 180 deg sting
    # mount"; its size is lost, so the cut-away is drawn schematically (hatched).
    ax.add_patch(plt.Rectangle((0.0, -1.6 * w), 0.18 * length, 3.2 * w, fc="white",
                               ec="k", lw=0.5, hatch="////", zorder=3))
    ax.annotate("portion of body removed for the\n180-deg sting mount (size lost)",
                (0.12 * length, -1.6 * w), (-0.62 * length, -0.95 * big_r), fontsize=6,
                arrowprops=dict(arrowstyle="->", lw=0.5))
    if not tilt:
        ax.text(-0.45 * length, w + 0.05 * big_r, "sting", fontsize=6, ha="center")
    else:
        ax.plot([0, 1.2 * cx], [0, 0], "k-.", lw=0.5)
        ax.text(0.95 * cx, 0.3 * big_r,
                f"sting {nose_angle_deg:.2f} deg off\nnose centre line", fontsize=6,
                ha="center")
    return 1.08 * length


def model_drawing(ax, model, scale, mount, number, callouts):
    """Dimensioned side view of one wind-tunnel model with a schematic sting (Figs. 1, 2).

    The outline, length, c.g. (Table I, body diameters aft of the nose), base diameter,
    nose radius and sphere-cone tangency are computed from :func:`~trailblazer.note.bodies.body`
    at the model scale, in inches; beside a dimension stands the surviving callout of the
    note's drawing read as it (:data:`CALLOUT_READINGS`), and the panel's other surviving
    callouts are listed.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    model : {"model1", "model2"}
    scale : {"0.117", "0.102"}
        Wind-tunnel scale of the panel (p. 4).
    mount : {"rear", "side", "nose"}
        Sting mount of the panel: (a), (b) and (c) of the figure.
    number : {"01", "02"}
        The figure's number, which names its callouts (``fig01a.c1531`` ...).
    callouts : dict
        ``data/figure_callouts.csv`` by key (:func:`~trailblazer.note.data.load_values`):
        inches, and the nose-sting angle :data:`NOSE_STING_ANGLE_KEY` in degrees.

    Returns
    -------
    pandas.DataFrame
        The outline drawn: columns ``model``, ``scale``, ``mount``, ``x_in`` (from the nose
        tip) and ``r_in`` (radius), inches.
    """
    b = bodies.body(model, scale)
    x, r = b.profile(80)
    big_r, length, rn = b.base_radius, b.length, b.nose_radius
    xcg = bodies.moment_center_x(model, scale)
    prefix = f"fig{number}{PANEL_LETTER[mount]}."
    panel = {k: v for k, v in callouts.items() if k.startswith(prefix) and ".c" in k}
    note = {what: panel[k] for k, what in CALLOUT_READINGS.items() if k in panel}
    others = [v for k, v in panel.items() if k not in CALLOUT_READINGS]
    ax.fill(np.r_[x, x[::-1]], np.r_[r, -r[::-1]], fc="0.88", ec="k", lw=1.0, zorder=2)
    nose_angle = callouts[NOSE_STING_ANGLE_KEY] if model == "model2" else 0.0
    x_diameter = _draw_sting(ax, model, mount, length, big_r, xcg, 0.09 * b.base_diameter,
                             nose_angle)
    # centre line and c.g.
    ax.plot([-0.1 * length, 1.1 * length], [0, 0], "k-.", lw=0.4, zorder=4)
    ax.plot(xcg, 0, marker="$\\oplus$", ms=10, color="k", zorder=5)
    # length above the body, c.g. between it and the body (both clear of every sting)
    dimension_line(ax, (0, 1.55 * big_r), (length, 1.55 * big_r), f"{length:.3f}",
                   note=note.get("length"), note_offset=(0, 0.2 * big_r))
    ax.plot([0, 0], [0, 1.6 * big_r], "k", lw=0.3)
    ax.plot([length, length], [big_r, 1.6 * big_r], "k", lw=0.3)
    dimension_line(ax, (0, 1.2 * big_r), (xcg, 1.2 * big_r), f"c.g. {xcg:.3f}",
                   note=note.get("cg"), note_offset=(0, -0.17 * big_r))
    ax.plot([xcg, xcg], [0, 1.25 * big_r], "k", lw=0.3, zorder=4)
    # base diameter, with extension lines from the base corners when it stands off the base
    if x_diameter > 1.1 * length:
        for y in (big_r, -big_r):
            ax.plot([length, x_diameter + 0.03 * length], [y, y], "k", lw=0.3)
    dimension_line(ax, (x_diameter, -big_r), (x_diameter, big_r), f"{b.base_diameter:.3f}",
                   note=note.get("base_diameter"), note_offset=(0.12 * length, 0),
                   rotation=90)
    a = np.radians(135)
    ax.annotate(f"R {rn:.3f}", (rn + rn * np.cos(a), rn * np.sin(a)),
                (-0.3 * length, 0.95 * big_r), fontsize=7,
                arrowprops=dict(arrowstyle="->", lw=0.6))
    # sphere-cone tangency: a dotted line through the body, labelled below it
    ax.plot([b.tangency_x] * 2, [b.tangency_radius, -1.12 * big_r], "k:", lw=0.5, zorder=4)
    ax.text(b.tangency_x, -1.15 * big_r, f"tangency x = {b.tangency_x:.3f}", fontsize=6,
            ha="right" if mount == "side" else "left", va="top")
    ax.text(0.72 * length, 0.86 * big_r, f"{b.half_angle_deg:.2f} deg", fontsize=6, zorder=4)
    style = dict(transform=ax.transAxes, fontsize=6, color=NOTE_COLOR, style="italic",
                 va="bottom", ha="left")
    if others:
        ax.text(1.02, 0.02, "other surviving callouts\n(meaning lost):\n"
                + ", ".join(f"{v:.3f}" for v in others), **style)
    elif not panel:
        ax.text(1.02, 0.02, "no callout of this\npanel survives", **style)
    ax.set_aspect("equal")
    ax.set_xlim(-0.7 * length, 1.72 * length)
    ax.set_ylim(-1.75 * big_r, 1.95 * big_r)
    ax.axis("off")
    return pd.DataFrame({"model": model, "scale": scale, "mount": mount,
                         "x_in": x, "r_in": r})


# Fig. 3: orthographic view from beside, slightly ahead of and above the body, so the blunt
# nose shows and the afterbodies stand out behind the base; light from above the viewer.
_TOWARD_VIEWER = np.array([-0.35, -0.85, 0.40])
_TOWARD_VIEWER /= np.linalg.norm(_TOWARD_VIEWER)
_SCREEN_RIGHT = np.cross([0.0, 0.0, 1.0], _TOWARD_VIEWER)
_SCREEN_RIGHT /= np.linalg.norm(_SCREEN_RIGHT)
_SCREEN_UP = np.cross(_TOWARD_VIEWER, _SCREEN_RIGHT)
_LIGHT = _TOWARD_VIEWER + np.array([-0.3, -0.2, 0.9])
_LIGHT /= np.linalg.norm(_LIGHT)

#: Grey tone (RGB) of each mesh component in the renderings of Fig. 3.
MESH_TONES = {"nose": (0.74, 0.75, 0.78), "cone": (0.74, 0.75, 0.78),
              "base": (0.62, 0.63, 0.66), "nozzle": (0.42, 0.42, 0.44),
              "antenna": (0.86, 0.87, 0.90)}


def project(points):
    """Screen coordinates and depth toward the viewer of 3-D points, Fig. 3's view.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Points in body axes, ft.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        Right and up on the screen, and depth toward the viewer, ft (an orthonormal frame,
        so lengths are kept).
    """
    points = np.asarray(points, dtype=float)
    return points @ _SCREEN_RIGHT, points @ _SCREEN_UP, points @ _TOWARD_VIEWER


def view_limits(meshes, margin=0.06):
    """Common screen limits of a set of meshes, so that every panel has one scale.

    Parameters
    ----------
    meshes : iterable of trailblazer.geometry.mesh.TriMesh
    margin : float
        Padding on every side, as a fraction of the larger screen extent.

    Returns
    -------
    ((float, float), (float, float))
        ``(x_min, x_max), (y_min, y_max)`` on the screen, in the meshes' unit (ft).
    """
    pts = np.concatenate([m.vertices for m in meshes])
    sx, sy, _ = project(pts)
    pad = margin * max(np.ptp(sx), np.ptp(sy))
    return (sx.min() - pad, sx.max() + pad), (sy.min() - pad, sy.max() + pad)


def render_mesh(ax, mesh, title, limits):
    """Shaded orthographic rendering of a closed mesh: back faces culled, far faces first.

    Each face is shaded by its component's :data:`MESH_TONES` tone times a Lambert factor
    of the light from above the viewer.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    mesh : trailblazer.geometry.mesh.TriMesh
        With ``component`` names among the keys of :data:`MESH_TONES`.
    title : str
    limits : ((float, float), (float, float))
        Screen limits, from :func:`view_limits`.

    Returns
    -------
    int
        The number of faces drawn (those facing the viewer).
    """
    from matplotlib.collections import PolyCollection

    front = mesh.normals @ _TOWARD_VIEWER > 0.0
    tris = mesh.vertices[mesh.faces][front]
    sx, sy, depth = project(tris.reshape(-1, 3))
    polygons = np.stack([sx, sy], axis=-1).reshape(-1, 3, 2)
    order = np.argsort(depth.reshape(-1, 3).mean(axis=1))
    lambert = np.clip(mesh.normals[front] @ _LIGHT, 0.0, 1.0)
    tone = np.array([MESH_TONES[c] for c in mesh.component[front]])
    colors = np.clip(tone * (0.55 + 0.5 * lambert)[:, None], 0.0, 1.0)[order]
    # edges in the face colour close the hairline seams between neighbouring triangles
    ax.add_collection(PolyCollection(polygons[order], facecolors=colors, edgecolors=colors,
                                     linewidths=0.25, antialiased=True))
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(title, fontsize=8)
    return int(front.sum())


def scale_bar(ax, limits, length_ft=1.0):
    """A full-scale length bar in the lower left corner of a rendering's panel.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    limits : ((float, float), (float, float))
        The panel's screen limits, ft (:func:`view_limits`).
    length_ft : float
        Length of the bar, ft.

    Returns
    -------
    (float, float)
        Screen x of the bar's two ends, ft.
    """
    (x0, x1), (y0, y1) = limits
    x, y = x0 + 0.04 * (x1 - x0), y0 + 0.05 * (y1 - y0)
    ax.plot([x, x + length_ft], [y, y], color="k", lw=1.2, solid_capstyle="butt")
    ax.text(x + 0.5 * length_ft, y + 0.02 * (y1 - y0), f"{length_ft:g} ft", ha="center",
            va="bottom", fontsize=7)
    return x, x + length_ft


#: Colours of the computed Fig. 4 panels: background, body silhouette, impact region, shadow.
FIG4_COLORS = {"background": "#8c8c8c", "body": "#141414", "impact": "#fff2a8",
               "shadow": "#d0d0d0"}

#: What each configuration is called in the panels' titles and captions.
CONFIGURATION_WORDS = bodies.CONFIGURATION_WORDS


def _frame_panel(ax, color, text):
    """A coloured frame round a panel and a warning in its lower part."""
    for side in ax.spines.values():
        side.set_edgecolor(color)
        side.set_linewidth(2.0)
    ax.text(0.5, 0.12, text, transform=ax.transAxes, ha="center", va="bottom", color="white",
            fontsize=6.5, zorder=6, bbox=dict(fc=color, ec="none", pad=1.5))


def fig4_panel(ax, data, alpha, half_width, half_height, raised=False):
    """Draw one computed Fig. 4 panel: silhouette, impact and shadow lines, bow shock.

    The view is centred on the body; a panel whose shock meets the body
    (:func:`~trailblazer.note.fig4.shock_meets_body`) is framed in red, one whose shock was
    steepened to clear the body (``raised``) in orange.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    data : pandas.DataFrame
        One panel of :func:`~trailblazer.note.fig4.panel_table` (body diameters).
    alpha : float
        Angle of attack, deg (written in the corner).
    half_width, half_height : float
        Half the extent of the view, body diameters.
    raised : bool
        Whether the shock estimate was steepened on a side.

    Returns
    -------
    bool
        True when the estimated shock meets the body (the estimate fails there).
    """
    from matplotlib.patches import Polygon

    background, body_color = FIG4_COLORS["background"], FIG4_COLORS["body"]
    ax.set_facecolor(background)
    body = data[data.element == "body"]
    # a thick edge keeps the thin antenna skirt visible as a solid black line
    ax.add_patch(Polygon(np.column_stack([body.x, body.y]), closed=True, fc=body_color,
                         ec=body_color, lw=1.8, zorder=3))
    for element, lw, ls in (("impact", 1.6, "-"), ("shadow", 0.6, "--")):
        for _, piece in data[data.element == element].groupby("piece"):
            ax.plot(piece.x, piece.y, color=FIG4_COLORS[element], lw=lw, ls=ls, zorder=4,
                    solid_capstyle="butt")
    for _, piece in data[data.element == "shock"].groupby("piece"):
        ax.plot(piece.x, piece.y, color="#262626", lw=1.8, zorder=2)
        ax.plot(piece.x, piece.y, color="white", lw=0.8, zorder=2)
    cx = 0.5 * (body.x.min() + body.x.max())
    cy = 0.5 * (body.y.min() + body.y.max())
    ax.set_xlim(cx - half_width, cx + half_width)
    ax.set_ylim(cy - half_height, cy + half_height)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.text(0.04, 0.95, f"$\\alpha$ = {alpha:g}$\\degree$", transform=ax.transAxes,
            va="top", color="white", fontsize=9, zorder=6,
            bbox=dict(fc=background, ec="none", pad=1.0))
    meets = fig4.shock_meets_body(data)
    if meets:
        _frame_panel(ax, "#c00000", "estimate fails here:\nshock meets the body")
    elif raised:
        _frame_panel(ax, "#b35900", "shock steepened to clear\nthe body: least reliable")
    ax.text(0.5, 0.03, "COMPUTED ESTIMATE", transform=ax.transAxes, ha="center",
            va="bottom", color="#ffd0d0", fontsize=6.5, weight="bold")
    return meets


def fig4_plate(model, panels, summary, title):
    """The computed Fig. 4 plate of one model: a column per configuration, a row per angle.

    Parameters
    ----------
    model : {"model1", "model2"}
    panels : pandas.DataFrame
        Every panel of :func:`~trailblazer.note.fig4.panel_table`, concatenated.
    summary : pandas.DataFrame
        One row per panel: ``model``, ``configuration``, ``alpha_deg`` and ``raised``
        (the shock estimate steepened on a side).
    title : str
        The plate's title.

    Returns
    -------
    fig : matplotlib.figure.Figure
    failed : list of (str, float)
        ``(configuration, alpha_deg)`` of the panels whose shock meets the body, in the
        order drawn (by column, then row).
    """
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    rows = fig4.fig4_panels()[model]
    n_rows = max(len(angles) for _, angles in rows)
    length = bodies.configuration(model, "nozzle_antenna").overall_length
    length /= bodies.body(model).base_diameter
    half = 0.62 * length + 0.45
    size = 7.5 / max(len(rows), 3)
    fig, axes = plt.subplots(n_rows, len(rows), figsize=(size * len(rows), size * n_rows + 0.9),
                             squeeze=False)
    failed = []
    for c, (configuration, angles) in enumerate(rows):
        for r in range(n_rows):
            if r >= len(angles):
                axes[r, c].axis("off")
                continue
            alpha = angles[r]
            sel = panels[(panels.model == model) & (panels.configuration == configuration)
                         & (panels.alpha_deg == alpha)]
            raised = bool(summary[(summary.model == model)
                                  & (summary.configuration == configuration)
                                  & (summary.alpha_deg == alpha)]["raised"].any())
            if fig4_panel(axes[r, c], sel, alpha, half, half, raised):
                failed.append((configuration, alpha))
        axes[0, c].set_title(CONFIGURATION_WORDS[configuration], fontsize=9)
    handles = [Line2D([], [], color="white", lw=1.2, label="estimated bow shock"),
               Line2D([], [], color=FIG4_COLORS["impact"], lw=2.6,
                      label="Newtonian impact region"),
               Line2D([], [], color=FIG4_COLORS["shadow"], lw=0.9, ls="--",
                      label="shadow region"),
               Line2D([], [], color=FIG4_COLORS["body"], lw=6,
                      label="body silhouette (pitch plane)")]
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=8, frameon=True,
               facecolor=FIG4_COLORS["background"], labelcolor="black")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout(rect=(0, 0.9 / (size * n_rows + 0.9), 1, 1 - 0.5 / (size * n_rows + 0.9)))
    return fig, failed


def tornado_panel(ax, key, result, tornado):
    """One panel of a tornado diagram: one reading changed at a time, for one stated output.

    A bar spans the value at the primary reading (vertical line) and the value with one
    parameter's alternative reading (blue: larger, red: smaller), labelled by the reading
    in the register's words; the grey band is what the note's value and tolerance accept.
    Readings that move the output by less than a thousandth of its tolerance
    (:func:`~trailblazer.note.study.analysis.tolerance_scale`) are left out.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    key : str
        A statement of :func:`~trailblazer.note.study.statements.statements`.
    result : dict
        A study's result (its ``summary`` and ``tornado`` entries).
    tornado : pandas.DataFrame
        :func:`~trailblazer.note.study.tables.tornado_rows` of ``result``.

    Returns
    -------
    pandas.DataFrame
        The readings drawn as bars, top to bottom (empty when there is no value at the
        primary reading or no reading moves it).
    """
    from matplotlib.ticker import MaxNLocator

    from trailblazer.note.study.analysis import tolerance_scale
    from trailblazer.note.study.register import reading_words

    entry = result["summary"][key]
    rows = tornado[tornado["statement"] == key].dropna(subset=["value"])
    base = result["tornado"][key]["primary"]
    lo, hi = (math.inf if v is None else v for v in entry["accepted_interval"])
    lo = -math.inf if entry["accepted_interval"][0] is None else lo
    ax.set_title(textwrap.fill(f"{entry['claim_id'] or 'p. 9'}: {entry['description']}", 48),
                 fontsize=8.5)
    ax.set_xlabel(entry["unit"], fontsize=8, labelpad=1)
    if base is None:
        ax.text(0.5, 0.5, "no value at the primary reading\n(the envelope never reopens: "
                "no neck)" if key.endswith("_neck") else "no value at the primary reading",
                ha="center", va="center", transform=ax.transAxes, fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
        return rows.iloc[:0]
    rows = rows[(rows["value"] - base).abs() > 1e-3 * tolerance_scale(key, base)]
    labels = []
    for y, (_, r) in enumerate(rows.iterrows()):
        ax.plot([base, r["value"]], [y, y], color="C0" if r["value"] >= base else "C3", lw=5)
        # the reading in the register's words, on one line
        labels.append(textwrap.shorten(reading_words(r["parameter"], r["reading"]), 68,
                                       placeholder=" ..."))
    if not labels:
        ax.text(0.5, 0.5, "no reading moves it", ha="center", va="center",
                transform=ax.transAxes, fontsize=8)
    ax.axvline(base, color="k", lw=0.8)
    # 8 pt at 11 in wide: about 10 px on the book's 968-px column
    ax.set_yticks(range(len(labels)), labels, fontsize=8)
    ax.tick_params(axis="x", labelsize=8)
    # at most four ticks: five-digit altitudes in ft ran together in the narrow panels
    ax.xaxis.set_major_locator(MaxNLocator(nbins=3))
    span = list(rows["value"]) + [base] + [v for v in (lo, hi) if math.isfinite(v)]
    pad = 0.08 * (max(span) - min(span) or abs(base) or 1.0)
    left, right = min(span) - pad, max(span) + pad
    ax.set_xlim(left, right)
    ax.axvspan(max(lo, left), min(hi, right), color="0.85", zorder=0)
    ax.set_ylim(len(labels) - 0.5 if labels else 0.5, -0.5)
    return rows


def tornado_legend(fig):
    """The key of the tornado diagrams, below the panels of ``fig``."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Line2D([], [], color="C0", lw=5, label="this reading raises the value"),
               Line2D([], [], color="C3", lw=5, label="this reading lowers the value"),
               Line2D([], [], color="k", lw=0.8, label="value at the primary reading"),
               Patch(color="0.85", label="accepted by the note's value and tolerance")]
    return fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, frameon=False)
