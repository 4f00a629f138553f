"""Drawing the coefficient figures of notebooks 07 and 07b: Figs. 5-8 and the panel studies.

The figures of the note's aerodynamics share one shape: per model an axes of a coefficient
against the angle of attack, the exact body-alone theory in air (wide black) and helium (gold
dashes), the panel method of the three configurations in colour, an optional band of the
pressure laws' spread, digitised points if a user supplied some, and the note's statements in
purple. :class:`CoefficientCurves` holds one build's curves and draws them;
:func:`draw_coefficient_figure` makes Figs. 5-7, :func:`draw_cm_against_cn` Fig. 8;
:func:`draw_error_grid` and :func:`draw_onset_study` the two figures of the panel method's
convergence (notebook 07b). The functions draw and return the figure; saving it (with its
data and caption) is the notebook's :func:`trailblazer.publish.export.save_figure`.

matplotlib is imported inside the functions, so importing this module costs nothing.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

__all__ = ["NOTE_STYLE", "HELIUM_COLOUR", "SPREAD_LABEL", "CONFIGURATION_LABEL",
           "CONFIGURATION_STYLE", "CoefficientCurves", "mark_angle", "note_box",
           "style_alpha_axis", "bottom_legend", "draw_coefficient_figure", "draw_cm_against_cn",
           "draw_error_grid", "draw_onset_study"]

#: Text style of what the note states (never data): purple italics.
NOTE_STYLE = {"color": "purple", "fontsize": 7.5, "style": "italic"}
#: Colour of the helium theory, drawn in dashes over the air theory.
HELIUM_COLOUR = "#e6a100"
#: Legend label of the band of the preset pressure laws.
SPREAD_LABEL = "theory spread (pressure laws)"
#: Legend names of the three tested configurations in Figs. 5-8.
CONFIGURATION_LABEL = {"body": "body alone", "nozzle": "body with nozzle",
                       "nozzle_antenna": "body with nozzle and antenna"}
#: Line colour and dash of each configuration's panel curve.
CONFIGURATION_STYLE = {"body": {"color": "C0", "ls": "-"}, "nozzle": {"color": "C1", "ls": "-."},
                       "nozzle_antenna": {"color": "C2", "ls": (0, (5, 1.5))}}


@dataclass
class CoefficientCurves:
    """The curves of Figs. 5-8 of one build, by model.

    Parameters
    ----------
    theory, helium : dict
        model -> :class:`trailblazer.aero.newtonian.Coefficients` of the exact body-alone
        theory in air (0-180 deg) and in helium (its test range).
    panel : dict
        model -> configuration -> ``{"alpha_deg", "CN", "CA", "Cm"}`` arrays of the panel
        method in air; the configurations in the order they are drawn.
    spread : dict
        model -> configuration -> :func:`trailblazer.note.law_study.panel_spread` result
        (``alpha_deg`` and ``<coefficient>_min`` / ``_max``); empty: no band is drawn.
    digitised : pandas.DataFrame
        Digitised points (:func:`trailblazer.note.digitised.as_coefficient_table`), possibly
        empty.
    labels, styles : dict
        configuration -> legend name, and -> ``plot`` keywords (colour, dash).
    """

    theory: dict
    helium: dict
    panel: dict
    spread: dict
    digitised: pd.DataFrame
    labels: dict = field(default_factory=lambda: dict(CONFIGURATION_LABEL))
    styles: dict = field(default_factory=lambda: dict(CONFIGURATION_STYLE))

    @property
    def configurations(self) -> tuple[str, ...]:
        """The configurations of the panel curves, in drawing order."""
        return tuple(next(iter(self.panel.values())))

    @property
    def legend_room(self) -> float:
        """Height fraction of a figure kept under the axes for the legend (more with the band)."""
        return 0.09 if self.spread else 0.07

    def table(self, model: str, panel_source: str) -> pd.DataFrame:
        """Tidy rows of one model: the theory in air and helium, then each panel curve.

        Columns ``model, configuration, medium, source, alpha_deg, CN, CA, Cm``;
        ``panel_source`` names the panel rows' source (e.g. its mesh).
        """
        rows = []
        for medium, res in (("air", self.theory[model]), ("helium", self.helium[model])):
            rows.append(pd.DataFrame({"model": model, "configuration": "body", "medium": medium,
                                      "source": "exact Newtonian theory",
                                      "alpha_deg": res.alpha_deg, "CN": res.CN, "CA": res.CA,
                                      "Cm": res.Cm}))
        for c in self.configurations:
            r = self.panel[model][c]
            rows.append(pd.DataFrame({"model": model, "configuration": c, "medium": "air",
                                      "source": panel_source, "alpha_deg": r["alpha_deg"],
                                      "CN": r["CN"], "CA": r["CA"], "Cm": r["Cm"]}))
        return pd.concat(rows, ignore_index=True)

    def spread_table(self, model: str) -> pd.DataFrame:
        """Tidy rows of one model's band: the smallest, then the largest value per configuration."""
        rows = []
        for c in self.configurations:
            s = self.spread[model][c]
            for end in ("min", "max"):
                rows.append(pd.DataFrame({"model": model, "configuration": c, "medium": "air",
                                          "source": f"{SPREAD_LABEL}, {end}imum",
                                          "alpha_deg": s["alpha_deg"], "CN": s[f"CN_{end}"],
                                          "CA": s[f"CA_{end}"], "Cm": s[f"Cm_{end}"]}))
        return pd.concat(rows, ignore_index=True)

    def figure_table(self, panel_source: str) -> pd.DataFrame:
        """The data of Figs. 5-7: every model's rows, the digitised points, then the band's rows.

        The band's rows come last, so that the rest of the file does not depend on whether
        the band is drawn.
        """
        frames = [self.table(m, panel_source) for m in self.theory]
        if len(self.digitised):
            frames.append(self.digitised.drop(columns="figure"))
        if self.spread:
            frames += [self.spread_table(m) for m in self.theory]
        return pd.concat(frames, ignore_index=True)

    def draw(self, ax, model: str, quantity: str) -> None:
        """The theory, the panel curves and (if any) the band of one model's ``quantity``."""
        # The exact theory is drawn wide and under the panel lines, so the panel method's
        # body-alone line (which lies on it) shows as a thin line inside a black one.
        theory, helium = self.theory[model], self.helium[model]
        ax.plot(theory.alpha_deg, theory[quantity], color="k", lw=2.6, zorder=2,
                label="theory (body alone), air")
        # helium in gold dashes on top: where it equals the air theory it shows inside the
        # black line
        ax.plot(helium.alpha_deg, helium[quantity], color=HELIUM_COLOUR, lw=1.3,
                ls=(0, (3, 2)), zorder=5, label="theory (body alone), helium")
        for c in self.configurations:
            r = self.panel[model][c]
            ax.plot(r["alpha_deg"], r[quantity], lw=1.0, zorder=3, **self.styles[c],
                    label=f"panel method: {self.labels[c]}")
        if self.spread:
            # light bands under every line, in the configuration's colour; no markers
            for c in self.configurations:
                s = self.spread[model][c]
                ax.fill_between(s["alpha_deg"], s[f"{quantity}_min"], s[f"{quantity}_max"],
                                lw=0, color=self.styles[c]["color"], alpha=0.16, zorder=1)
            ax.fill_between([], [], [], color="0.5", alpha=0.3, lw=0, label=SPREAD_LABEL)

    def draw_digitised(self, ax, model: str, quantity: str, figure: int) -> None:
        """Digitised points of one model in one of Figs. 5-7, as open symbols (none: nothing)."""
        if not len(self.digitised):
            return
        d = self.digitised
        pts = d[(d.model == model) & (d.figure == figure)]
        for (c, medium), g in pts.groupby(["configuration", "medium"]):
            ax.plot(g["alpha_deg"], g[quantity], marker="o" if medium == "air" else "^",
                    mfc="none", ls="none", color=self.styles[c]["color"],
                    label=f"digitised: {self.labels[c]}, {medium}")

    def bottom_legend(self, fig, ax, ncol: int = 2) -> None:
        """The legend of ``ax`` under the axes of ``fig``; the band's key in three colours."""
        bottom_legend(fig, ax, [self.styles[c]["color"] for c in self.configurations], ncol)


def bottom_legend(fig, ax, band_colours, ncol: int = 2) -> None:
    """The legend of ``ax`` centred at the bottom of ``fig``.

    If the band of the pressure laws is among the entries, its key shows ``band_colours``
    side by side (one patch per configuration).
    """
    from matplotlib.legend_handler import HandlerTuple
    from matplotlib.patches import Patch

    handles, labels = ax.get_legend_handles_labels()
    extra = {}
    if SPREAD_LABEL in labels:
        handles[labels.index(SPREAD_LABEL)] = tuple(
            Patch(color=colour, alpha=0.3, lw=0) for colour in band_colours)
        extra["handler_map"] = {tuple: HandlerTuple(ndivide=None, pad=0.0)}
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=7.5, frameon=False,
               bbox_to_anchor=(0.5, 0.0), **extra)


def mark_angle(ax, alpha: float, text: str, color: str = "purple", side: str = "center") -> None:
    """A stated angle: a dotted vertical line and its label above the axes (no magnitude).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    alpha : float
        The angle, deg (data coordinates of the x axis).
    text : str
        The label, drawn in :data:`NOTE_STYLE` just above the axes.
    color : str
        Colour of the line.
    side : {"center", "left", "right"}
        Where the label sits relative to the line, for close neighbours.
    """
    ax.axvline(alpha, color=color, lw=0.8, ls=":", zorder=1)
    ha, dx = {"left": ("right", -2), "right": ("left", 2), "center": ("center", 0)}[side]
    ax.annotate(text, (alpha, 1.0), xycoords=("data", "axes fraction"), xytext=(dx, 3),
                textcoords="offset points", ha=ha, va="bottom", **NOTE_STYLE)


def note_box(ax, x: float, y: float, text: str, **kw) -> None:
    """A statement of the note at axes fraction (x, y), on white so no curve shows through.

    Keywords override :data:`NOTE_STYLE` (e.g. ``va="top"``).
    """
    style = dict(NOTE_STYLE)
    style.update(kw)
    ax.text(x, y, text, transform=ax.transAxes, zorder=6,
            bbox={"fc": "white", "ec": "none", "alpha": 0.85, "pad": 1.0}, **style)


def style_alpha_axis(ax) -> None:
    """The angle-of-attack axis of Figs. 5-7: 0 to 180 deg, ticks every 20 deg, a grid."""
    ax.set_xlim(0, 180)
    ax.set_xticks(np.arange(0, 181, 20))
    ax.set_xlabel(r"Angle of attack, $\alpha$, deg")
    ax.grid(True, lw=0.3)


#: Where the "(a) Model 1" tag of a panel sits: axes fraction and alignment.
_TAG_AT = {"upper right": (0.99, 0.97, "right", "top"),
           "lower left": (0.01, 0.015, "left", "bottom")}


def draw_coefficient_figure(curves: CoefficientCurves, quantity: str, figure: int, *,
                            annotate, ylabel: str, title: str, figsize=(7.5, 9.0),
                            tag_at: str = "upper right"):
    """One of Figs. 5-7: ``quantity`` against alpha, one axes per model, a shared legend.

    Parameters
    ----------
    curves : CoefficientCurves
    quantity : {"CN", "CA", "Cm"}
    figure : int
        The note's figure number (selects the digitised points).
    annotate : callable
        ``annotate(ax, model)`` adds the note's statements and sets the y range; it runs after
        the curves, before the axis labels.
    ylabel, title : str
        Label of the y axes; the figure's title.
    figsize : tuple of float
        Figure size, inches.
    tag_at : {"upper right", "lower left"}
        Corner of the "(a) Model 1" tag.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    x, y, ha, va = _TAG_AT[tag_at]
    fig, axes = plt.subplots(2, 1, figsize=figsize, sharex=True)
    for ax, m, tag in zip(axes, curves.theory, "ab", strict=True):
        curves.draw(ax, m, quantity)
        curves.draw_digitised(ax, m, quantity, figure)
        annotate(ax, m)
        ax.set_ylabel(ylabel)
        ax.text(x, y, f"({tag}) Model {m[-1]}", transform=ax.transAxes, ha=ha, va=va,
                fontsize=10)
        style_alpha_axis(ax)
    axes[0].set_xlabel("")
    curves.bottom_legend(fig, axes[0])
    fig.suptitle(title, fontsize=11)
    fig.tight_layout(rect=(0, curves.legend_room, 1, 0.98))
    return fig


def draw_cm_against_cn(curves: CoefficientCurves, alpha_max_deg: float, cn_axes: dict, *,
                       title: str):
    """Fig. 8: Cm against CN per model (rows) and configuration (columns), alpha up to a limit.

    Parameters
    ----------
    curves : CoefficientCurves
    alpha_max_deg : float
        Largest angle of the air curves drawn, deg (helium: its whole range).
    cn_axes : dict
        model -> (largest CN of the axis, array of the CN ticks).
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        The shared Cm axis reaches down to the lowest curve drawn, in steps of 0.2 (at least
        to -0.6), and up to 0.2.
    """
    import matplotlib.pyplot as plt

    models, configs = tuple(curves.theory), curves.configurations
    fig, axes = plt.subplots(2, 3, figsize=(7.5, 6.4), sharey=True)
    theory, helium, panel = curves.theory, curves.helium, curves.panel
    cm_low = min(min(float(np.min(panel[m][c]["Cm"][panel[m][c]["alpha_deg"] <= alpha_max_deg]))
                     for m in models for c in configs),
                 min(float(np.min(theory[m].Cm[theory[m].alpha_deg <= alpha_max_deg]))
                     for m in models))
    cm_bottom = min(-0.6, np.floor(cm_low / 0.2) * 0.2)
    for row, m in enumerate(models):
        sel = theory[m].alpha_deg <= alpha_max_deg
        cn_max, ticks = cn_axes[m]
        for col, c in enumerate(configs):
            ax = axes[row, col]
            ax.plot(theory[m].CN[sel], theory[m].Cm[sel], color="k", lw=2.4, zorder=2,
                    label="theory (body alone), air")
            ax.plot(helium[m].CN, helium[m].Cm, color=HELIUM_COLOUR, lw=1.2, ls=(0, (3, 2)),
                    zorder=5, label="theory (body alone), helium")
            r = panel[m][c]
            keep = r["alpha_deg"] <= alpha_max_deg
            ax.plot(r["CN"][keep], r["Cm"][keep], lw=1.0, zorder=3, **curves.styles[c],
                    label=f"panel method: {curves.labels[c]}")
            _draw_digitised_cm_cn(ax, curves, m, c)
            ax.axhline(0, color="0.3", lw=0.5)
            ax.set_xlim(0, cn_max)
            # no label at CN = 0 past the first column, so neighbouring labels cannot meet
            ax.set_xticks(ticks if col == 0 else ticks[1:])
            ax.tick_params(labelsize=7)
            ax.set_ylim(cm_bottom, 0.2)
            ax.grid(True, lw=0.3)
            if row == 0:
                ax.set_title(curves.labels[c], fontsize=8.5)
            if col == 0:
                ax.set_ylabel(f"({'ab'[row]}) Model {m[-1]}\n" + r"$C_m$", fontsize=9)
            ax.set_xlabel(r"$C_N$", fontsize=8)
    handles = {}
    for ax in axes.flat:
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(label, h)
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=3, fontsize=7.5,
               frameon=False)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return fig


def _draw_digitised_cm_cn(ax, curves, model, configuration):
    d = curves.digitised
    if not len(d):
        return
    pts = d[(d.model == model) & (d.figure == 8) & (d.configuration == configuration)]
    for medium, g in pts.groupby("medium"):
        ax.plot(g["CN"], g["Cm"], "o" if medium == "air" else "^", mfc="none",
                color=curves.styles[configuration]["color"], label=f"digitised, {medium}")


def draw_error_grid(study: pd.DataFrame, titles: dict, *, figure_n_around: int,
                    error_floor: float, floor_label: str, title: str):
    """The panel method's largest error against the number of facets, one axes per body.

    Parameters
    ----------
    study : pandas.DataFrame
        One row per model, configuration, shadow rule, mesh and coefficient, with columns
        ``model, configuration, rule, n_around, n_faces, coefficient, max_abs_error``
        (notebook 07b). Models are the rows of the grid, configurations its columns.
    titles : dict
        (model, configuration) -> title of its axes.
    figure_n_around : int
        ``n_around`` of the figure mesh, marked by a grey vertical line.
    error_floor : float
        The target's absolute floor, a red horizontal line labelled ``floor_label``.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        Solid lines: the fraction rule; dotted with open symbols: the centroid rule; a dashed
        line proportional to 1/N (second order in the facet size) through the first CA point
        of the fraction rule.
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    models = tuple(dict.fromkeys(study.model))
    configs = tuple(dict.fromkeys(study.configuration))
    fig, axes = plt.subplots(len(models), len(configs), figsize=(12, 7.5), sharex=True,
                             sharey=True)
    markers = {"CN": "o", "CA": "s", "Cm": "^"}
    colors = {"CN": "C0", "CA": "C1", "Cm": "C2"}
    for row, m in enumerate(models):
        for col, c in enumerate(configs):
            ax = axes[row, col]
            for rule, ls in (("fraction", "-"), ("centroid", ":")):
                sel = study[(study.model == m) & (study.configuration == c)
                            & (study.rule == rule)]
                for key in markers:
                    s = sel[sel.coefficient == key]
                    ax.loglog(s.n_faces, s.max_abs_error, ls=ls, marker=markers[key],
                              color=colors[key], mfc="none" if rule == "centroid" else None,
                              label=f"${key[0]}_{{{key[1:]}}}$, {rule} rule")
            s = study[(study.model == m) & (study.configuration == c)
                      & (study.rule == "fraction") & (study.coefficient == "CA")]
            n_ref = s.n_faces.to_numpy(dtype=float)
            ax.loglog(n_ref, s.max_abs_error.iloc[0] * n_ref[0] / n_ref, "k--", lw=0.8,
                      label=r"$\propto 1/N$: second order in the facet size")
            ax.axhline(error_floor, color="C3", lw=1, label=floor_label)
            fig_faces = s[s.n_around == figure_n_around].n_faces
            if len(fig_faces):
                ax.axvline(fig_faces.iloc[0], color="0.5", lw=0.8)
            ax.set_title(titles[(m, c)], fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            ax.xaxis.set_minor_formatter(NullFormatter())
            if row == len(models) - 1:
                ax.set_xlabel("number of facets N")
            if col == 0:
                ax.set_ylabel("max over alpha of |panel - exact|")
    handles, labels = axes[0, -1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, -0.06))
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def draw_onset_study(onset: pd.DataFrame, extrapolated: dict, labels: dict, *, bands: dict,
                     boundary_deg: float, free_stream_bound_deg: float, title: str):
    """The antenna onset angle of both shadow rules against the mesh, with the note's bands.

    Parameters
    ----------
    onset : pandas.DataFrame
        One row per model and mesh: ``model, n_around, antenna_onset_alpha_deg,
        antenna_onset_centroid_rule_alpha_deg`` (meshes in increasing order).
    extrapolated : dict
        model -> the centroid rule's onset extrapolated to zero facet size, deg (a star right
        of the finest mesh).
    labels : dict
        model -> its name in the legend.
    bands : dict
        legend label -> (low, high) of an onset band the note states, deg (air, then helium).
    boundary_deg : float
        The note's physical boundary angle, deg (a black line).
    free_stream_bound_deg : float
        The geometric onset: the free-stream line past the base shoulder to the lip, deg.
    title : str
        Title of the axes.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i, (label, band) in enumerate(bands.items()):
        ax.axhspan(*band, color=f"C{i}", alpha=0.12, label=label)
    ax.axhline(boundary_deg, color="k", lw=1.2,
               label=f"physical boundary angle {boundary_deg:g} deg (p. 5)")
    for i, m in enumerate(labels):
        s = onset[onset.model == m]
        ax.semilogx(s.n_around, s.antenna_onset_centroid_rule_alpha_deg, marker="os"[i],
                    color=f"C{i + 2}", mfc="none", label=f"centroid rule, {labels[m]}")
        ax.semilogx(s.n_around, s.antenna_onset_alpha_deg, marker="os"[i], color=f"C{i + 2}",
                    ls="--", label=f"fraction rule, {labels[m]}")
        ax.plot([s.n_around.iloc[-1] * 1.6], [extrapolated[m]], marker="*", ms=11,
                color=f"C{i + 2}", ls="none",
                label=f"centroid rule extrapolated, {m.replace('model', 'model ')}")
    ax.axhline(free_stream_bound_deg, color="0.4", ls=":", lw=1,
               label="free-stream line past the shoulder to the lip (geometry)")
    ax.set_xticks(sorted(set(onset.n_around)))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("vertices per ring n_around (n_along = n_around / 2)")
    ax.set_ylabel("antenna onset angle of attack, deg")
    ax.set_ylim(8, 30)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return fig
