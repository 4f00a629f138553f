"""``python -m trailblazer aero BODY.toml -o TABLE.csv [--scenario SCENARIO.toml]``."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from trailblazer.aerotable.bodyfile import load_body_file
from trailblazer.aerotable.table import coefficient_table, header_lines, write_table

__all__ = ["aero_command"]


def aero_command(body_path, output_path, scenario_path=None, *, workers=1,
                 scheduler=None) -> int:
    """Command-line entry: the coefficient table of a body file, optionally its flight table.

    ``workers`` local processes (or the Dask cluster at ``scheduler``) share the sweep
    (:func:`trailblazer.aerotable.table.coefficient_table`).

    Returns
    -------
    int
        0: table written (and the scenario's ``[aero]`` table replaced); 2: a bad body file,
        output path or scenario file, or a table the scenario cannot take (nothing
        written); 4: the table or the scenario could not be written; 130: interrupted.
    """
    from trailblazer.aerotable.scenario_aero import scenario_text, write_scenario_aero
    from trailblazer.motion.scenario import check_output_path

    try:
        spec = load_body_file(body_path)
        if Path(output_path).resolve() == Path(body_path).resolve():
            raise ValueError(f"output {output_path} is the body file itself; refusing to "
                             "overwrite the input (give another -o path)")
        output_path = check_output_path(output_path, body_path)
        if scenario_path is not None:
            scenario_path = Path(scenario_path)
            if not scenario_path.is_file():
                raise ValueError(f"{scenario_path}: scenario file not found (--scenario "
                                 "replaces the [aero] table of an existing scenario)")
            check_output_path(output_path, scenario_path)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    start = time.perf_counter()
    try:
        table, info = coefficient_table(spec, workers=workers, scheduler=scheduler)
    except KeyboardInterrupt:
        print(f"error: {spec.name}: interrupted; nothing written", file=sys.stderr)
        return 130
    except ValueError as exc:
        print(f"error: {spec.source}: {exc}", file=sys.stderr)
        return 2
    text = None
    if scenario_path is not None:
        try:
            text = scenario_text(spec, table, scenario_path)
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    try:
        write_table(table, header_lines(spec, info), output_path)
    except OSError as exc:
        print(f"error: output {output_path}: could not be written: {exc.strerror or exc}",
              file=sys.stderr)
        return 4
    print(f"{spec.name}: {len(table)} rows in {time.perf_counter() - start:.1f} s -> "
          f"{output_path}", file=sys.stderr)
    if scenario_path is not None:
        try:
            write_scenario_aero(spec, table, scenario_path, text)
        except OSError as exc:
            print(f"error: {scenario_path}: could not be written: {exc.strerror or exc}",
                  file=sys.stderr)
            return 4
        print(f"{spec.name}: [aero] table written into {scenario_path}; fly it with "
              f"python -m trailblazer simulate {scenario_path} -o FLIGHT.csv", file=sys.stderr)
    return 0
