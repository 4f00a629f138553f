"""Timings of the exact-shadow reference (notebook 07b's settings; prints only).

Run: python benchmarks/bench_exact_shadow.py

Model 1 with nozzle and antenna: the 44 study angles at n_phi = 256 (one call per
configuration in 07b) and a single angle at n_phi = 128 (one step of the maximum and trim
searches, about 40 of them per build).
"""

import numpy as np
from timing import best_of

from trailblazer.aero import exact_shadow
from trailblazer.aero.newtonian import PressureLaw
from trailblazer.note import bodies, conditions


def main():
    air = conditions.medium("air")
    law = PressureLaw.note(air.mach, air.gamma)
    body = bodies.body("model1")
    config = bodies.configuration("model1", "nozzle_antenna")
    args = (law.nose, bodies.moment_center_x("model1"), body.base_area, body.base_diameter)
    alpha = np.unique(np.r_[np.linspace(0.0, 180.0, 37),
                            [10.8, 78.0, 147.0, 172.0, 174.0, 176.0, 178.0]])
    t = best_of(lambda: exact_shadow.coefficients(config, alpha, *args, n_phi=256), repeat=1)
    print(f"exact_shadow, 44 angles, n_phi 256: {t:.1f} s")
    t = best_of(lambda: exact_shadow.coefficients(config, 172.0, *args, n_phi=128), repeat=3)
    print(f"exact_shadow, one angle, n_phi 128: {t * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
