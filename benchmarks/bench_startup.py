"""Start-up of the command line (plain script; prints, asserts nothing).

Whole-process CPU seconds (user + system of the child) of ``python -m trailblazer --help``
(goal 0.5 s), ``python -c "import trailblazer"`` and ``python -m trailblazer simulate
scenarios/nesc_case01.toml`` (goal 1 s), best of ``--repeat`` runs. With ``--old-root DIR``
the same commands run first with the package of another checkout (on ``PYTHONPATH``) and the
new/old ratios are printed. The engine is compiled ahead of time by ``tasks.py``; without
that build Numba compiles it on the first run of a checkout (run once before timing).

Run: python benchmarks/bench_startup.py [--old-root ../old-checkout] [--repeat 3]
"""

import argparse
import os
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _cpu(command, root: Path) -> float:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    env = dict(os.environ, PYTHONPATH=str(root))
    subprocess.run(command, cwd=root, env=env, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def timings(root: Path, repeat: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        commands = {
            "--help": [sys.executable, "-m", "trailblazer", "--help"],
            "import trailblazer": [sys.executable, "-c", "import trailblazer"],
            "simulate nesc_case01": [sys.executable, "-m", "trailblazer", "simulate",
                                     "scenarios/nesc_case01.toml", "-o",
                                     str(Path(tmp) / "case01.csv"), "-q"],
        }
        _cpu(commands["simulate nesc_case01"], root)      # compile / fill the caches
        return {name: min(_cpu(c, root) for _ in range(repeat))
                for name, c in commands.items()}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--old-root", type=Path, default=None)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    old = timings(args.old_root.resolve(), args.repeat) if args.old_root else None
    new = timings(ROOT, args.repeat)
    for name, seconds in new.items():
        ratio = f", new/old {seconds / old[name]:.2f} (old {old[name]:.2f} s)" if old else ""
        print(f"{name}: {seconds:.2f} s CPU{ratio}; load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
