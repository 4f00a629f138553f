"""The engine against JSBSim on the note's model 1 reentry: CPU time and agreement.

Plain script (prints, asserts nothing). Needs JSBSim, a benchmark-only dependency::

    .venv/bin/python -m pip install -r benchmarks/requirements.txt
    .venv/bin/python benchmarks/bench_engine_jsbsim.py [--dt 1e-4]

The flight is ``scenarios/trailblazer_model1.toml`` (250 000 ft to the 80 000 ft floor) with
the US 1976 atmosphere in place of ARDC 1959, which JSBSim does not have. The script writes

- that scenario, for ``python -m trailblazer simulate`` (DOP853, rtol 1e-8);
- a JSBSim aircraft file made from the same scenario: the mass and inertia, the scenario's
  spherical non-rotating planet (``<planet>``), the CA, CN and x_cp tables in total angle of
  attack (JSBSim's linear table lookup holds the end values where the engine refuses an
  angle above its table), the normal force in the plane of body x and the air velocity, its
  moment about the c.g. and the pitch damping q S l Cmq (l / 2V) on the air-relative q and r;
  the aerodynamic reference point at the c.g.;

then runs each in its own process (JSBSim with all four integrators set to Adams-Bashforth 4,
``--dt`` step, its initial body rates relative to the rotating Earth, here the planet's rate
being zero) and prints the CPU time (user + system) of each process and their ratio, and
the largest differences over the common output instants before the floor: altitude (goal
0.1 ft), total angle of attack (goal 1e-3 deg) and JSBSim's geodetic latitude against the
engine's. It also times the floor of any engine process (:data:`FLOOR_SCRIPT`: NumPy and the
compiled engine loaded) and says whether the engine ran compiled ahead of time (built by
``tasks.py``; see :mod:`trailblazer.motion.engine_core`) or by Numba's JIT.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "trailblazer_model1.toml"
#: JSBSim's enum for Adams-Bashforth 4 (FGPropagate: 0 none, 1 rect. Euler, 2 trapezoidal,
#: 3 AB2, 4 AB3, 5 AB4).
ADAMS_BASHFORTH_4 = 5
#: What every engine process pays before it integrates anything.
FLOOR_SCRIPT = """import numpy as np

from trailblazer.motion.engine_core import load

print(load().ahead_of_time)
"""


def scenario_us1976(text: str) -> str:
    """The scenario text with the US 1976 atmosphere (the only line that changes)."""
    if 'model = "ardc1959"' not in text:
        raise ValueError("the scenario's atmosphere line is not model = \"ardc1959\"")
    return text.replace('model = "ardc1959"', 'model = "us1976"')


def _table(name, alpha, values):
    rows = "\n".join(f"          {a:.10g} {v:.10g}" for a, v in zip(alpha, values, strict=True))
    return f"""    <function name="aero/{name}">
      <table>
        <independentVar lookup="row">aero/alpha-total-deg</independentVar>
        <tableData>
{rows}
        </tableData>
      </table>
    </function>"""


def aircraft_xml(spec: dict) -> str:
    """A JSBSim aircraft file of the scenario ``spec`` (its TOML as a dict), English units."""
    from trailblazer.motion.planet import PLANETS
    from trailblazer.units import FT

    vehicle, aero = spec["vehicle"], spec["aero"]
    planet = PLANETS[spec["planet"]["model"]]
    radius_ft = planet.equatorial_radius_m / FT
    polar_ft = planet.polar_radius_m / FT
    gm_ft3 = planet.gm_m3_s2 / FT**3
    ixx, iyy, izz = vehicle["inertia_slug_ft2"]
    alpha = aero["alpha_deg"]
    d, xcg = aero["diameter_ft"], aero["xcg_over_diameter"]
    area, length, cmq = aero["reference_area_ft2"], aero["reference_length_ft"], \
        aero["cmq_per_rad"]
    # arm (x_cg - x_cp) d, ft: the normal force's moment arm (c.p. along +x from the c.g.)
    arm = [(xcg - x) * d for x in aero["xcp_over_diameter"]]
    transverse = "<sqrt><sum><pow><property>velocities/v-aero-fps</property><v>2</v></pow>" \
                 "<pow><property>velocities/w-aero-fps</property><v>2</v></pow></sum></sqrt>"
    return f"""<?xml version="1.0"?>
<!-- Written by trailblazer benchmarks/bench_engine_jsbsim.py from {SCENARIO.name} -->
<fdm_config name="tb_model1" version="2.0" release="BETA">
  <planet>
    <semimajor_axis unit="FT">{radius_ft:.12g}</semimajor_axis>
    <semiminor_axis unit="FT">{polar_ft:.12g}</semiminor_axis>
    <rotation_rate unit="RAD/SEC">{planet.rotation_rate_rad_s:.12g}</rotation_rate>
    <GM unit="FT3/SEC2">{gm_ft3:.12g}</GM>
    <J2>{planet.j2:.12g}</J2>
  </planet>
  <metrics>
    <wingarea unit="FT2">{area}</wingarea>
    <wingspan unit="FT">{length}</wingspan>
    <chord unit="FT">{length}</chord>
    <location name="AERORP" unit="IN"><x>0</x><y>0</y><z>0</z></location>
    <location name="EYEPOINT" unit="IN"><x>0</x><y>0</y><z>0</z></location>
    <location name="VRP" unit="IN"><x>0</x><y>0</y><z>0</z></location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2">{ixx}</ixx>
    <iyy unit="SLUG*FT2">{iyy}</iyy>
    <izz unit="SLUG*FT2">{izz}</izz>
    <emptywt unit="LBS">{vehicle["weight_lb"] / 9.80665 * FT * 32.174049:.12g}</emptywt>
    <location name="CG" unit="IN"><x>0</x><y>0</y><z>0</z></location>
  </mass_balance>
  <ground_reactions/>
  <propulsion/>
  <aerodynamics>
    <function name="aero/transverse-fps">
      <product><v>1</v>{transverse}</product>
    </function>
    <function name="aero/alpha-total-deg">
      <product><v>57.29577951308232</v>
        <atan2><property>aero/transverse-fps</property>
               <property>velocities/u-aero-fps</property></atan2></product>
    </function>
{_table("ca", alpha, aero["ca"])}
{_table("cn", alpha, aero["cn"])}
{_table("arm-ft", alpha, arm)}
    <function name="aero/damping-ftlbf-s">
      <product><property>aero/qbar-psf</property><v>{area * length * cmq * length / 2}</v>
        <quotient><v>1</v><property>velocities/vt-fps</property></quotient></product>
    </function>
    <function name="aero/normal-per-fps">
      <product><property>aero/qbar-psf</property><v>{area}</v><property>aero/cn</property>
        <quotient><v>1</v><property>aero/transverse-fps</property></quotient></product>
    </function>
    <axis name="AXIAL">
      <function name="aero/axial-lbf">
        <product><property>aero/qbar-psf</property><v>{area}</v>
                 <property>aero/ca</property></product>
      </function>
    </axis>
    <axis name="SIDE">
      <function name="aero/side-lbf">
        <product><v>-1</v><property>aero/normal-per-fps</property>
                 <property>velocities/v-aero-fps</property></product>
      </function>
    </axis>
    <axis name="NORMAL">
      <function name="aero/normal-lbf">
        <product><property>aero/normal-per-fps</property>
                 <property>velocities/w-aero-fps</property></product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/pitch-ftlbf">
        <sum>
          <product><property>aero/arm-ft</property><property>aero/normal-per-fps</property>
                   <property>velocities/w-aero-fps</property></product>
          <product><property>aero/damping-ftlbf-s</property>
                   <property>velocities/q-aero-rad_sec</property></product>
        </sum>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/yaw-ftlbf">
        <sum>
          <product><v>-1</v><property>aero/arm-ft</property>
                   <property>aero/normal-per-fps</property>
                   <property>velocities/v-aero-fps</property></product>
          <product><property>aero/damping-ftlbf-s</property>
                   <property>velocities/r-aero-rad_sec</property></product>
        </sum>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
"""


def initial_conditions(spec: dict) -> dict:
    """JSBSim ``ic/*`` values of the scenario's start (the engine's own reading of it)."""
    from trailblazer.motion.rigidbody import dcm_from_euler_321
    from trailblazer.motion.scenario import parse_scenario
    from trailblazer.units import FT

    sim = parse_scenario(spec, source="bench")
    start = sim.initial
    c_body_to_ned = dcm_from_euler_321(*start.euler_rad)
    u, v, w = c_body_to_ned.T @ np.asarray(start.velocity_ned_m_s) / FT
    yaw, pitch, roll = start.euler_rad
    lat = start.latitude_rad
    we = sim.planet.rotation_rate_rad_s
    # JSBSim's initial rates are relative to the rotating Earth; the engine's to inertial
    # space: subtract the Earth's rate (0, 0, we) in body axes.
    earth_body = c_body_to_ned.T @ np.array([we * math.cos(lat), 0.0, -we * math.sin(lat)])
    p, q, r = np.asarray(start.body_rate_wrt_inertial_rad_s) - earth_body
    return {"ic/lat-geod-deg": math.degrees(lat), "ic/long-gc-deg": math.degrees(
        start.longitude_rad), "ic/h-sl-ft": start.altitude_m / FT,
        "ic/u-fps": u, "ic/v-fps": v, "ic/w-fps": w, "ic/psi-true-deg": math.degrees(yaw),
        "ic/theta-deg": math.degrees(pitch), "ic/phi-deg": math.degrees(roll),
        "ic/p-rad_sec": p, "ic/q-rad_sec": q, "ic/r-rad_sec": r}


def run_jsbsim(root: Path, ic: dict, dt: float, duration: float, out_step: float,
               floor_ft: float, out: Path) -> None:
    """Fly the aircraft of ``root`` and write time, altitude, total angle, latitude (CSV)."""
    import jsbsim

    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    fdm.load_model("tb_model1")
    for name in ("rate/rotational", "rate/translational", "position/rotational",
                 "position/translational"):
        fdm[f"simulation/integrator/{name}"] = ADAMS_BASHFORTH_4
    fdm.set_dt(dt)
    for key, value in ic.items():
        fdm[key] = value
    fdm.run_ic()
    every = int(round(out_step / dt))
    rows, step = [], 0
    while True:
        if step % every == 0:
            rows.append((fdm.get_sim_time(), fdm["position/h-sl-ft"],
                         fdm["aero/alpha-total-deg"], fdm["position/lat-geod-deg"]))
            if rows[-1][1] <= floor_ft or rows[-1][0] >= duration:
                break
        fdm.run()
        step += 1
    np.savetxt(out, np.array(rows), delimiter=",", header="time,h_ft,alpha_deg,lat_deg",
               comments="")


def _cpu_of(command, env=None) -> float:
    """User + system CPU seconds of one child process running ``command`` (its standard
    output discarded; its errors shown)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(command, check=True, cwd=ROOT, env=env, stdout=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dt", type=float, default=1e-4, help="JSBSim step, s")
    parser.add_argument("--jsbsim-child", nargs=2, metavar=("WORKDIR", "OUT"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    text = scenario_us1976(SCENARIO.read_text())
    spec = tomllib.loads(text)
    floor_ft = spec["run"]["altitude_floor_ft"]
    out_step = spec["run"]["output_step_s"]
    if args.jsbsim_child:
        work, out = (Path(p) for p in args.jsbsim_child)
        ic = json.loads((work / "ic.json").read_text())
        run_jsbsim(work, ic, args.dt, spec["run"]["duration_s"], out_step, floor_ft, out)
        return 0
    with tempfile.TemporaryDirectory(prefix="bench_jsbsim_") as tmp:
        work = Path(tmp)
        (work / "aircraft" / "tb_model1").mkdir(parents=True)
        (work / "aircraft" / "tb_model1" / "tb_model1.xml").write_text(aircraft_xml(spec))
        (work / "ic.json").write_text(json.dumps(initial_conditions(spec)))
        scenario = work / "tb_model1_us1976.toml"
        scenario.write_text(text)
        ours_csv, jsb_csv = work / "engine.csv", work / "jsbsim.csv"
        env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
        cpu_engine = _cpu_of([sys.executable, "-m", "trailblazer", "simulate", str(scenario),
                              "-o", str(ours_csv), "-q"], env)
        cpu_jsbsim = _cpu_of([sys.executable, str(Path(__file__).resolve()), "--dt",
                              str(args.dt), "--jsbsim-child", str(work), str(jsb_csv)], env)
        # the floor of any engine run: NumPy and the compiled engine loaded (a first,
        # untimed run writes Numba's cache when the engine is not built ahead of time)
        (work / "floor.py").write_text(FLOOR_SCRIPT)
        ahead = subprocess.run([sys.executable, str(work / "floor.py")], check=True, env=env,
                               capture_output=True, text=True).stdout.strip()
        cpu_floor = _cpu_of([sys.executable, str(work / "floor.py")], env)
        import pandas as pd

        ours = pd.read_csv(ours_csv)
        jsb = pd.read_csv(jsb_csv)
    t_ours = ours["time"].to_numpy()
    t_jsb = jsb["time"].to_numpy()
    end = min(t_ours[-2], t_jsb[-2])        # before either reaches the floor
    common = np.round(t_jsb[t_jsb <= end] / out_step).astype(int)
    index = {k: i for i, k in enumerate(np.round(t_ours / out_step).astype(int))}
    rows = [(index[k], j) for j, k in enumerate(common) if k in index]
    i, j = (np.array(x) for x in zip(*rows, strict=True))
    dh = np.abs(ours["altitudeMsl_ft"].to_numpy()[i] - jsb["h_ft"].to_numpy()[j])
    da = np.abs(ours["totalAngleOfAttack_deg"].to_numpy()[i] - jsb["alpha_deg"].to_numpy()[j])
    dlat_ft = np.abs(ours["latitude_deg"].to_numpy()[i] - jsb["lat_deg"].to_numpy()[j]) \
        * math.pi / 180 * 20902259.84
    print(f"model 1 reentry, US 1976, 250 000 -> {floor_ft:.0f} ft; JSBSim 1.3.3 AB4 at "
          f"dt {args.dt:g} s; engine DOP853 rtol {spec['integrator']['rtol']:g}")
    print(f"  CPU (user+sys) of one process each: engine {cpu_engine:.2f} s, JSBSim "
          f"{cpu_jsbsim:.2f} s; engine / JSBSim = {cpu_engine / cpu_jsbsim:.2f} "
          f"(goal <= 1); load average {os.getloadavg()[0]:.1f}")
    kind = "ahead of time" if ahead == "True" else "by Numba's JIT (not built ahead of time)"
    print(f"  engine compiled {kind}; floor (a process loading NumPy and the engine): "
          f"{cpu_floor:.2f} s ({cpu_floor / cpu_jsbsim:.2f} x JSBSim)")
    print(f"  {len(i)} common instants to t = {end:.3f} s: max |dh| {dh.max():.4f} ft "
          f"(goal 0.1), max |d alpha_t| {da.max():.5f} deg (goal 1e-3), max |d latitude| "
          f"{dlat_ft.max():.4f} ft")
    return 0


if __name__ == "__main__":
    sys.exit(main())
