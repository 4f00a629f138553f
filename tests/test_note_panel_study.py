"""The convergence study's reductions (notebook 07b) and the observed order of convergence."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from trailblazer.aero.convergence import observed_order
from trailblazer.note import panel_study

CONFIGS = ("body", "nozzle", "nozzle_antenna")


@pytest.mark.parametrize("order", [0.5, 1.0, 2.0, 3.0])
def test_observed_order_of_a_power_law_is_its_exponent(order):
    n = np.array([24.0, 36.0, 48.0, 72.0, 96.0])
    assert observed_order(n, 0.3 * n**-order) == pytest.approx(order, rel=1e-12)


def test_observed_order_of_two_meshes_is_the_log_ratio():
    assert observed_order([48, 96], [0.02, 0.006]) == pytest.approx(
        np.log(0.02 / 0.006) / np.log(2.0), rel=1e-12)


def test_an_error_falling_as_one_over_the_facets_is_second_order_in_the_facet_size():
    n_faces = np.array([576.0, 2304.0, 9216.0])
    assert observed_order(np.sqrt(n_faces), 5.0 / n_faces) == pytest.approx(2.0, rel=1e-12)


def test_observed_order_approaches_the_leading_term():
    # e = h^2 + h^3: the order tends to 2 as the mesh is refined
    n = np.array([1e3, 2e3])
    h = 1.0 / n
    assert observed_order(n, h**2 + h**3) == pytest.approx(2.0, abs=1e-3)
    # exactly: log2(e1 / e2) = 2 + log2((1 + h1) / (1 + h2)) for n2 = 2 n1
    exact = 2.0 + np.log2((1.0 + h[0]) / (1.0 + h[1]))
    assert observed_order(n, h**2 + h**3) == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize(("resolution", "error"), [([10, 10], [0.1, 0.05]), ([10, 20], [0.1, 0.0]),
                                                   ([10, 20, 40], [0.1, 0.05]), ([-1, 2], [1, 1])])
def test_observed_order_refuses_what_has_no_order(resolution, error):
    with pytest.raises(ValueError):
        observed_order(resolution, error)


def _curve(c, key):
    """Made-up coefficients with known features: CN maxima at 80 and 85 deg, one trim at
    175 deg (stable) with nozzle and antenna, CA tied between body and nozzle."""
    peak, height = {"body": (80.0, 2.0), "nozzle": (82.0, 2.1), "nozzle_antenna": (85.0, 2.2)}[c]

    def f(alpha):
        a = np.radians(np.atleast_1d(np.asarray(alpha, dtype=float)))
        if key == "CN":
            return height * np.cos(a - np.radians(peak))
        if key == "CA":
            return np.full(a.shape, {"body": -1.0, "nozzle": -1.0, "nozzle_antenna": -0.8}[c])
        trim = 175.0 if c == "nozzle_antenna" else 200.0   # the nozzle has none below 180
        return -np.sin(a - np.radians(trim))
    return f


def test_afterbody_statements_find_the_known_maxima_trims_and_orderings():
    s = panel_study.afterbody_statements(_curve, CONFIGS, max_step_deg=2.0, trim_step_deg=1.0,
                                         tol_deg=0.001)
    assert s["nozzle_antenna"]["alpha_cn_max_deg"] == pytest.approx(85.0, abs=0.01)
    assert s["body"]["cn_max"] == pytest.approx(2.0, rel=1e-8)
    assert s["cn_max_increase_percent_nozzle_antenna"] == pytest.approx(10.0, rel=1e-6)
    assert s["nozzle_antenna"]["trim_angles_deg"] == [pytest.approx(175.0, abs=0.01)]
    assert s["nozzle_antenna"]["stable_trim_angles_deg"] == s["nozzle_antenna"]["trim_angles_deg"]
    assert s["nozzle"]["trim_angles_deg"] == []
    for angle in ("180", "174"):
        assert s[f"ca_at_{angle}"] == {"body": -1.0, "nozzle": -1.0, "nozzle_antenna": -0.8}
        assert s[f"abs_ca_order_at_{angle}"] == "body=nozzle>nozzle_antenna"


def test_convergence_results_give_second_order_for_errors_in_one_over_n():
    # each coefficient converges at its own rate in the facet count N (CN ~ N^-1/2, CA ~
    # N^-1, Cm ~ N^-3/2), so reading another coefficient than CA gives another order than
    # CA's 2 in the facet size h ~ N^-1/2
    meshes = [(24, 12), (48, 24), (96, 48)]
    power = {"CN": 0.5, "CA": 1.0, "Cm": 1.5}
    rows = []
    for m, scale in (("model1", 1.0), ("model2", 3.0)):
        for a, b in meshes:
            n_faces = 2 * a * b
            for k in ("CN", "CA", "Cm"):
                rows.append({"model": m, "coefficient": k, "n_around": a, "n_along": b,
                             "n_faces": n_faces,
                             "max_rel_error": scale * 10.0 / n_faces ** power[k]})
    out = panel_study.convergence_results(pd.DataFrame(rows), meshes, (48, 24), ("model1",
                                                                               "model2"))
    assert out["observed_order_ca"] == {"model1": pytest.approx(2.0, rel=1e-12),
                                        "model2": pytest.approx(2.0, rel=1e-12)}
    # the largest error on a mesh is model 2's CN, the slowest to converge
    assert out["max_rel_error_finest"] == pytest.approx(3.0 * 10.0 / (2 * 96 * 48) ** 0.5)
    assert out["max_rel_error_figure_mesh"] == pytest.approx(3.0 * 10.0 / (2 * 48 * 24) ** 0.5)
    assert out["meshes"] == ["24x12", "48x24", "96x48"] and out["figure_mesh"] == "48x24"
    assert out["model2"]["n_faces"] == [576, 2304, 9216]
    assert out["model1"]["max_rel_error_CA"] == pytest.approx([10 / 576, 10 / 2304, 10 / 9216])
    assert out["model1"]["max_rel_error_Cm"] == pytest.approx(
        [10 / n ** 1.5 for n in (576, 2304, 9216)])


def test_exact_shadow_results_take_the_figure_mesh_and_leave_the_body_out_of_the_median():
    rows = []
    for m in ("model1", "model2"):
        for i, c in enumerate(CONFIGS):
            for rule, factor in (("fraction", 1.0), ("centroid", 4.0)):
                for n in (48, 72):
                    for j, k in enumerate(("CN", "CA", "Cm")):
                        error = factor * (i + 1) * (j + 1) * 1e-3 * 48 / n
                        rows.append({"model": m, "configuration": c, "rule": rule,
                                     "n_around": n, "coefficient": k, "max_abs_error": error,
                                     "target_ratio": error / 5e-3})
    study = pd.DataFrame(rows)
    orders = pd.DataFrame([{"model": m, "configuration": c, "order_fraction": 2.0 + i / 10,
                            "order_centroid": [5.0, 1.0, 1.2][i],
                            "richardson_max_abs_error": 1e-4, "finest_max_abs_error": 2e-4}
                           for m in ("model1", "model2") for i, c in enumerate(CONFIGS)]
                          ).set_index(["model", "configuration"])
    out = panel_study.exact_shadow_results(study, orders, alpha_deg=np.array([0.0, 90.0]),
                                           settings={"n_phi": 64}, figure_n_around=72,
                                           models=("model1", "model2"), configurations=CONFIGS)
    # fraction rule on the 72 mesh: the largest is nozzle and antenna's Cm, 3 * 3 * 1e-3 * 2/3
    assert out["figure_mesh_max_abs_error"] == pytest.approx(6e-3)
    assert out["figure_mesh_max_target_ratio_centroid_rule"] == pytest.approx(4 * 6e-3 / 5e-3)
    assert out["observed_order_fraction_min"] == 2.0
    assert out["observed_order_centroid_median"] == pytest.approx(1.1)  # body's 5.0 left out
    assert out["model2"]["nozzle"]["figure_mesh_max_abs_error"] == pytest.approx(
        {"CN": 2e-3 * 2 / 3, "CA": 4e-3 * 2 / 3, "Cm": 6e-3 * 2 / 3})
    assert out["model1"]["nozzle_antenna"]["observed_order_fraction"] == pytest.approx(2.2)
    assert out["alpha_deg"] == [0.0, 90.0]


def test_onset_results_read_the_finest_mesh_last():
    # the finest mesh's onset is the last row, not the largest, and every input is distinct
    onset = pd.DataFrame({"n_around": [24, 48], "n_along": [12, 24],
                          "antenna_onset_alpha_deg": [19.9, 19.6],
                          "antenna_onset_centroid_rule_alpha_deg": [22.0, 21.0]})
    out = panel_study.onset_results(onset, extrapolated_deg=20.0, free_stream_bound_deg=18.0,
                                    physical_boundary_deg=10.8)
    assert out["onset_meshes"] == ["24x12", "48x24"]
    assert out["antenna_onset_alpha_deg_finest"] == 19.6
    assert out["antenna_onset_alpha_deg_by_mesh"] == [19.9, 19.6]
    assert out["antenna_onset_centroid_rule_alpha_deg_by_mesh"] == [22.0, 21.0]
    assert (out["antenna_onset_alpha_deg_extrapolated"], out["free_stream_shadow_boundary_deg"],
            out["physical_boundary_angle_deg"]) == (20.0, 18.0, 10.8)
