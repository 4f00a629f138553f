"""The compiled DOP853 against SciPy's ``solve_ivp(method="DOP853")``, its tableau against
Hairer's as SciPy holds it, and the ahead-of-time build against Numba's JIT.

SciPy is the independent reference here: the same method and step controller, written
in NumPy. The two sum the stages in different orders, and the error estimate is a small
difference of large stage values, so step sizes agree to about 1e-7 relative after a few
steps and whole trajectories to the integrators' own error (a few ``rtol``), not to the bit.
"""

from __future__ import annotations

import dataclasses
import importlib.util
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import dop853_coefficients as hairer
from scipy.integrate._ivp.common import select_initial_step

from trailblazer.motion import dop853_slots as s
from trailblazer.motion import engine_core, stepping
from trailblazer.motion.integrate import (
    initial_state_vector,
    output_instants,
    right_hand_side,
    simulate,
)
from trailblazer.motion.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent


def _scenario(name, **changes):
    sim = load_scenario(ROOT / "scenarios" / f"{name}.toml")
    return dataclasses.replace(sim, **changes) if changes else sim


def _reference(sim, dense=False):
    """solve_ivp's DOP853 on the same right-hand side, outputs and floor event."""
    st = sim.integrator
    events = []
    if sim.altitude_floor_m is not None:
        from trailblazer.motion import kernels

        data = kernels.pack(sim)

        def floor(t, y):
            return kernels.altitude(t, y, data) - sim.altitude_floor_m
        floor.terminal, floor.direction = True, -1.0
        events.append(floor)
    return solve_ivp(right_hand_side(sim), (0.0, sim.duration_s),
                     initial_state_vector(sim.planet, sim.initial), method="DOP853",
                     t_eval=output_instants(sim), rtol=st.rtol, atol=st.atol_vector(),
                     max_step=st.max_step_s, events=events or None, dense_output=dense)


def _rows(solution):
    rows = solution.y.T.copy()
    if solution.t_events is not None and len(solution.t_events[0]):
        rows = np.vstack([rows, solution.y_events[0]])
    rows[:, 6:10] /= np.linalg.norm(rows[:, 6:10], axis=1, keepdims=True)
    return rows


def test_tableau_is_hairers_as_scipy_holds_it():
    """The stored DOP853 coefficients equal SciPy's copy of Hairer's, to the bit."""
    stored = engine_core.coefficients()
    for name in engine_core.COEFFICIENT_NAMES:
        assert np.array_equal(stored[name], getattr(hairer, name)), name


def test_first_step_and_steps_follow_scipys_controller():
    """Hairer's initial step equals SciPy's to 1e-15; the first accepted steps end where
    SciPy's do to 1e-6 of a step (their error estimates differ only by rounding)."""
    from scipy.integrate import DOP853

    sim = _scenario("nesc_case04")
    st = sim.integrator
    a = stepping.run_arrays(sim, False)
    a.update(engine_core.coefficients())
    engine = engine_core.load()
    assert engine.start(a["y"], a["f"], a["ytmp"], a["atol"], a["data"], a["ext"],
                        a["work"], a["reals"], a["ints"], a["g"]) == 0
    f = right_hand_side(sim)
    y0 = initial_state_vector(sim.planet, sim.initial)
    h0 = select_initial_step(f, 0.0, y0, sim.duration_s, st.max_step_s, f(0.0, y0), 1.0, 7,
                             st.rtol, st.atol_vector())
    assert a["reals"][s.R_H_ABS] == pytest.approx(h0, rel=1e-15)
    reference = DOP853(f, 0.0, y0, sim.duration_s, rtol=st.rtol, atol=st.atol_vector(),
                       max_step=st.max_step_s)
    a["ints"][s.I_MAX_STEPS] = 10 ** 6
    a["reals"][s.R_NEXT_REPORT], a["reals"][s.R_INTERVAL] = 0.0, 1e-12   # back every step
    previous = 0.0
    for _ in range(6):
        reference.step()
        assert engine.advance(*(a[k] for k in stepping.ADVANCE_ARGS)) == s.PROGRESS
        t = a["reals"][s.R_T]
        assert abs(t - reference.t) <= 1e-6 * (reference.t - previous)
        previous = reference.t


@pytest.mark.parametrize("name, tolerance", [("nesc_case02", 1e-9), ("nesc_case06", 1e-7),
                                             ("trailblazer_model1", 2e-5)])
def test_flight_agrees_with_solve_ivp(name, tolerance):
    """Every state column within ``tolerance`` of its largest value, the same number of
    rows, the altitude floor's time within 1e-8 relative, and at most 5 % more function
    evaluations (model 1, rtol 1e-8: its spinning rates carry the integrators' own error,
    about 1e-5 of their amplitude, so the two differ by that much)."""
    sim = _scenario(name)
    ours, ref = simulate(sim), _reference(sim)
    rows = _rows(ref)
    if ref.t_events is not None and len(ref.t_events[0]):
        assert ours.time_s[-1] == pytest.approx(ref.t_events[0][0], rel=1e-8)
    assert ours.state.shape == rows.shape
    scale = np.maximum(np.abs(rows).max(axis=0), 1e-300)
    assert np.max(np.abs(ours.state - rows) / scale) < tolerance
    assert ours.n_function_evaluations <= 1.05 * ref.nfev


def test_model1_is_as_accurate_as_solve_ivp():
    """Against the same flight at rtol 1e-13, the compiled DOP853 at the scenario's rtol 1e-8
    errs no more than 3 times SciPy's DOP853 does, in each of position, velocity, attitude
    and rates (measured: 1.1e-6, 3.8e-6, 1.0e-6 and 4.8e-6 of each column's largest value,
    SciPy 5.3e-7, 3.1e-6, 1.1e-6 and 4.6e-6)."""
    sim = _scenario("trailblazer_model1")
    tight = dataclasses.replace(sim, integrator=dataclasses.replace(sim.integrator,
                                                                    rtol=1e-13))
    truth = simulate(tight).state
    ours, theirs = simulate(sim).state, _rows(_reference(sim))
    n = min(len(truth), len(ours), len(theirs)) - 1         # the rows before the floor
    scale = np.abs(truth[:n]).max(axis=0)
    for group in (slice(0, 3), slice(3, 6), slice(6, 10), slice(10, 13)):
        ours_error = np.max(np.abs(ours[:n, group] - truth[:n, group]) / scale[group])
        their_error = np.max(np.abs(theirs[:n, group] - truth[:n, group]) / scale[group])
        assert ours_error <= 3.0 * their_error, (group, ours_error, their_error)


def test_dense_solution_agrees_with_scipys_odesolution():
    """The continuous solution at 500 random instants and at every breakpoint (lower
    segment taken, as OdeSolution) within 1e-9 of the largest state value."""
    sim = _scenario("nesc_case02")
    ours, ref = simulate(sim, dense=True).dense, _reference(sim, dense=True).sol
    assert ours.t_min == ref.t_min and ours.t_max == pytest.approx(ref.t_max, rel=1e-12)
    times = np.sort(np.random.default_rng(3).uniform(ref.t_min, ref.t_max, 500))
    for t in (times, np.asarray(ours.ts[1:-1])):
        a, b = ours(t), ref(t)
        assert a.shape == b.shape == (13, t.size)
        assert np.max(np.abs(a - b)) < 1e-9 * np.abs(b).max()
    assert ours(0.5).shape == (13,)
    k = len(ours.ts) // 2
    assert np.array_equal(ours(ours.ts[k]), ours(np.array([ours.ts[k]]))[:, 0])


def test_source_hash_names_a_changed_source(tmp_path, monkeypatch):
    """A changed byte of a compiled source gives another module name, so a module built from
    the old source is never loaded; asking for a module that is not built is ImportError."""
    for name in engine_core.SOURCES:
        (tmp_path / name).write_bytes((engine_core.HERE / name).read_bytes())
    monkeypatch.setattr(engine_core, "HERE", tmp_path)
    before = engine_core.module_name()
    with (tmp_path / "dop853.py").open("a") as f:
        f.write("\n")
    assert engine_core.module_name() != before
    monkeypatch.setattr(engine_core, "_LOADED", {})
    with pytest.raises(ImportError):
        engine_core.load(True)
    assert engine_core.load().ahead_of_time is False


@pytest.mark.slow
def test_ahead_of_time_build_gives_the_jit_numbers(tmp_path):
    """The engine built ahead of time into a fresh folder flies model 1 to the same numbers
    as Numba's JIT of the same source (both plain IEEE double: equal to 1e-13 relative)."""
    path = engine_core.build(tmp_path, quiet=True)
    spec = importlib.util.spec_from_file_location(engine_core.module_name(), path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert not list(tmp_path.glob("tmp*")), "the build's scratch folder is left"
    sim = _scenario("trailblazer_model1")
    runs = []
    for engine in (module, engine_core.load(False)):
        a = stepping.run_arrays(sim, False)
        a.update(engine_core.coefficients())
        engine.start(a["y"], a["f"], a["ytmp"], a["atol"], a["data"], a["ext"], a["work"],
                     a["reals"], a["ints"], a["g"])
        while engine.advance(*(a[k] for k in stepping.ADVANCE_ARGS)) == s.PROGRESS:
            pass
        n = a["ints"][s.I_N_OUT]
        runs.append((a["out_y"][:n].copy(), a["ints"][s.I_NFEV]))
    (aot, aot_nfev), (jit, jit_nfev) = runs
    assert aot_nfev == jit_nfev and aot.shape == jit.shape
    scale = np.abs(jit).max(axis=0)
    assert np.max(np.abs(aot - jit) / scale) <= 1e-13
