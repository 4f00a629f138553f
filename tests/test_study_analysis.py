"""Study designs and analysis against closed forms and the claims register's own numbers."""

import numpy as np
import pytest

from trailblazer.note.study import analysis, design
from trailblazer.note.study.register import parameters
from trailblazer.note.study.statements import STATEMENTS, claim, judge


def _statement(key):
    return next(s for s in STATEMENTS if s.key == key)


def test_judging_uses_the_claims_tolerances():
    """C66: 0.8 deg +/- 0.2; C55: 15-20 deg with 0.2 deg slack; exposure: <= 0."""
    s = _statement("m1_damped_envelope_80kft")
    assert claim(s).note_value == 0.8
    assert judge(s, 0.95) and judge(s, 0.65) and not judge(s, 1.05) and not judge(s, 0.55)
    onset = _statement("m1_antenna_onset_air")
    assert judge(onset, 19.8) and judge(onset, 14.9) and not judge(onset, 10.8)
    exposed = _statement("m1_antenna_never_exposed")
    assert judge(exposed, -4.8) and not judge(exposed, 4.2)
    assert not judge(s, float("nan"))


def test_consistency_checks_are_judged_by_their_own_verdict():
    """C72 (largest dynamic pressure, a consistency check: Fig. 11's q axis ends at 14 000
    lb/ft^2) passes as 'consistent'; the judge counted only 'reproduced' and so never passed
    a consistency statement."""
    s = _statement("m1_max_q")
    c = claim(s)
    assert c.group == "consistency" and c.tolerance.rule == "le"
    assert judge(s, 0.75 * c.note_value) and not judge(s, 1.07 * c.note_value)


def test_accepted_intervals_and_tolerance_scales():
    a = analysis._acceptance(claim(_statement("m1_damped_envelope_80kft")))
    assert a == pytest.approx((0.6, 1.0))
    assert analysis._acceptance(claim(_statement("m1_antenna_onset_air"))) == pytest.approx(
        (14.8, 20.2))
    lo, hi = analysis._acceptance(claim(_statement("m1_speed_100kft")))
    assert (lo, hi) == pytest.approx((15900 * 0.97, 15900 * 1.03))
    assert analysis.tolerance_scale("m1_damped_envelope_80kft", 1.0) == pytest.approx(0.2)
    assert analysis.tolerance_scale("m1_speed_100kft", 1.0) == pytest.approx(0.03 * 15900)


def test_morris_recovers_the_slope_of_a_linear_response():
    """y = 3 u_1 (u_1 the unit coordinate of the first parameter): mu* = 3, others 0."""
    points = design.morris_points(6, seed=1)
    y = np.array([3.0 * p.unit[0] for p in points])
    table = {"m1_damped_envelope_80kft": {"values": y, "passes": y < 1.0}}
    result = analysis.morris_indices(points, table)["m1_damped_envelope_80kft"]
    first = parameters()[0].name
    assert result["basis"] == "value"
    assert result["mu_star"][first] == pytest.approx(3.0, rel=1e-9)
    assert max(v for k, v in result["mu_star"].items() if k != first) == pytest.approx(0.0)


def test_sobol_indices_of_an_additive_response():
    """y = u_1 + 2 u_2 on uniform inputs: S1 = 1/5 and 4/5, totals equal (no interaction)."""
    names = [p.name for p in parameters() if p.kind == "range"][:2]
    points = design.sobol_points(names, 256, seed=3)
    u = np.array([p.unit for p in points])
    y = u[:, 0] + 2.0 * u[:, 1]
    table = {"m1_damped_envelope_80kft": {"values": y, "passes": y < 1.0}}
    out = analysis.sobol_indices(points, table, names, seed=3)["m1_damped_envelope_80kft"]
    assert out["S1"][names[0]] == pytest.approx(0.2, abs=0.05)
    assert out["S1"][names[1]] == pytest.approx(0.8, abs=0.05)
    assert out["ST"][names[1]] == pytest.approx(0.8, abs=0.05)


def test_feasible_set_of_two_points():
    points = design.oat_points()[:2]
    table = {"a": {"values": np.array([1.0, 2.0]), "passes": np.array([True, False])},
             "b": {"values": np.array([1.0, 2.0]), "passes": np.array([True, True])},
             "c": {"values": np.array([1.0, 2.0]), "passes": np.array([False, False])}}
    f = analysis.feasible_set(points, table)
    assert f["best_count"] == 2 and f["best"] == ["primary"]
    assert f["never_reproduced"] == ["c"] and f["all_reproduced_by"] == []


def test_budget_is_not_exceeded():
    k = len(parameters())
    for n_runs in (200, 1000, 3000):
        b = design.allocate(n_runs, 3, 22, k, 40, 4)
        used = 3 * (22 + 40 + b["morris_trajectories"] * (k + 1) + b["sobol_base"] * 6)
        assert used <= n_runs or b["morris_trajectories"] == 2


def test_oat_design_changes_one_parameter_per_point():
    from trailblazer.note.study.register import primary_point

    base = primary_point()
    for d in design.oat_points()[1:]:
        assert sum(d.point[k] != base[k] for k in base) == 1


def test_study_subcommand_parses_its_options(monkeypatch):
    from trailblazer import cli
    from trailblazer.note.study import command

    seen = {}
    monkeypatch.setattr(command, "study_command", lambda **kw: seen.update(kw) or 0)
    assert cli.main(["study", "--runs", "12", "--workers", "1", "--scheduler",
                     "tcp://127.0.0.1:8786", "-q"]) == 0
    assert seen["runs"] == 12 and seen["workers"] == 1
    assert seen["scheduler"] == "tcp://127.0.0.1:8786" and seen["progress"] is False
