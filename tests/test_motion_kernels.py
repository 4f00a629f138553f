"""The compiled right-hand side (trailblazer.motion.kernels) against NumPy and the Python form.

The kernels replace NumPy's 3x3 products and the Python-float right-hand side with
compiled loops; they are a speed-up only, so the assertions are bit for bit: the products
against NumPy's own calls (the oracle), the right-hand side and whole runs against
:func:`~trailblazer.motion.integrate.derivatives`, the off-path states against its errors.
On a CPU where OpenBLAS rounds its products otherwise (``SAME_BITS`` false) the products
and right-hand side are held to rounding instead and the whole-run comparison is skipped.
``benchmarks/bench_engine.py`` repeats this on every state of the note's runs.
"""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from trailblazer.motion import integrate, kernels
from trailblazer.motion.integrate import SimulationError, derivatives, simulate
from trailblazer.motion.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
EPS = np.finfo(float).eps


def _with_signed_zeros(rng, shape):
    a = rng.standard_normal(shape) * 10.0 ** rng.integers(-4, 5, shape)
    zero = rng.random(shape) < 1 / 3
    a[zero] = np.where(rng.random(shape) < 0.5, 0.0, -0.0)[zero]
    return a


def _numpy_fuses_as_the_kernels() -> bool:
    """Whether NumPy's 3x3 products here are the kernels' chains of fused multiply-adds.

    OpenBLAS picks its kernels by CPU at run time; the kernels copy the order of the one
    this project's machines use (AVX-512). On a CPU where OpenBLAS rounds otherwise the
    compiled right-hand side is still right, to rounding, but no longer NumPy's bits.
    """
    rng = np.random.default_rng(11)
    for c, x in zip(rng.standard_normal((200, 3, 3)), rng.standard_normal((200, 3)),
                    strict=True):
        if (kernels.matvec(c, x).tobytes() != (c @ x).tobytes()
                or kernels.matvec_transposed(c, x).tobytes() != (c.T @ x).tobytes()):
            return False
    return True


SAME_BITS = _numpy_fuses_as_the_kernels()


def test_products_are_numpys_bit_for_bit():
    rng = np.random.default_rng(3)
    mats, vecs = _with_signed_zeros(rng, (20000, 3, 3)), _with_signed_zeros(rng, (20000, 4))
    for c, q in zip(mats, vecs, strict=True):
        x = q[:3].copy()
        pairs = ((kernels.matvec_transposed(c, x), c.T @ x, np.abs(c.T) @ np.abs(x)),
                 (kernels.matvec(c, x), c @ x, np.abs(c) @ np.abs(x)),
                 (np.array([kernels.squared_norm4(*q)]), np.array([q @ q]),
                  np.array([q @ q])))
        for ours, numpys, size in pairs:
            # any two orders of a 3- or 4-term dot product agree to 8 eps of sum |a_i x_i|
            assert np.all(np.abs(ours - numpys) <= 8 * EPS * size)
            if SAME_BITS:
                assert ours.tobytes() == numpys.tobytes()


@pytest.fixture(scope="module")
def reentry():
    """Model 1's scenario (a body of revolution over a sphere), 20 s of it."""
    sim = dataclasses.replace(load_scenario(ROOT / "scenarios" / "trailblazer_model1.toml"),
                              duration_s=20.0)
    return sim, simulate(sim)


def test_compiled_right_hand_side_is_derivatives_bit_for_bit(reentry):
    sim, result = reentry
    rhs = integrate._compiled(sim)
    assert rhs is not None          # the scenario is one the kernels cover
    rng = np.random.default_rng(4)
    rows = result.state
    for block in (rows, rows * (1.0 + 1e-7 * rng.standard_normal(rows.shape))):
        for t, y in zip(result.time_s, block, strict=True):
            ours, python = rhs(t, y, sim), derivatives(t, y, sim)
            if SAME_BITS:
                assert ours.tobytes() == python.tobytes()
            else:   # the 3x3 products round otherwise on this CPU (see SAME_BITS)
                np.testing.assert_allclose(ours, python, rtol=1e-12, atol=1e-12)


def test_run_is_the_python_forms_bit_for_bit(reentry, monkeypatch):
    if not SAME_BITS:
        pytest.skip("OpenBLAS rounds the 3x3 products otherwise on this CPU: the compiled "
                    "run is right to rounding but not the Python form's bits")
    sim, compiled = reentry
    monkeypatch.setattr(integrate, "_compiled", lambda sim: None)
    python = simulate(sim)
    assert compiled.time_s.tobytes() == python.time_s.tobytes()
    assert compiled.state.tobytes() == python.state.tobytes()
    assert (compiled.n_function_evaluations, compiled.status) == (
        python.n_function_evaluations, python.status)


def test_off_path_states_give_the_python_forms_errors(reentry):
    sim, result = reentry
    rhs = integrate._compiled(sim)
    y = result.state[0].copy()
    y[4] = np.nan
    messages = []
    for function in (rhs, derivatives):
        with pytest.raises(SimulationError, match="non-finite state") as info:
            function(1.0, y, sim)
        messages.append(str(info.value))
    turned = result.state[0].copy()
    turned[6:10] = (np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0)   # 90 deg from the velocity
    for function in (rhs, derivatives):
        with pytest.raises(ValueError, match="above the aerodynamic table") as info:
            function(1.0, turned, sim)
        messages.append(str(info.value))
    assert messages[0] == messages[1] and messages[2] == messages[3]
