"""Time of a long time history (plain script; prints, asserts nothing).

NESC check-case 2 for 0.99 s at an output step of 1e-6 s (990 001 rows): the run, the
NESC-named table (:func:`trailblazer.motion.outputs.time_history`, one compiled loop over
the rows) and the CSV (``write_time_history``), CPU seconds each. Goal: the table in
seconds, linear in the rows (it was about 58 s of Python per 990 001 rows before the
kernel built it).

Run: python benchmarks/bench_outputs.py [--rows-only]
"""

import dataclasses
import sys
import tempfile
import time
from pathlib import Path

from trailblazer.motion.integrate import simulate
from trailblazer.motion.outputs import time_history
from trailblazer.motion.scenario import load_scenario, write_time_history

ROOT = Path(__file__).resolve().parent.parent


def main():
    cpu = time.process_time
    base = load_scenario(ROOT / "scenarios" / "nesc_case02.toml")
    for step in (1e-5, 1e-6):
        sim = dataclasses.replace(base, duration_s=0.99, output_step_s=step)
        start = cpu()
        result = simulate(sim)
        t_run = cpu() - start
        start = cpu()
        table = time_history(result)
        t_table = cpu() - start
        line = (f"{len(table):7d} rows: simulate {t_run:.2f} s, table {t_table:.2f} s "
                f"({t_table / len(table) * 1e6:.2f} us per row)")
        if "--rows-only" not in sys.argv:
            with tempfile.TemporaryDirectory() as tmp:
                start = cpu()
                write_time_history(table, Path(tmp) / "long.csv")
                line += f", CSV {cpu() - start:.2f} s"
        print(line + " (CPU)")


if __name__ == "__main__":
    main()
