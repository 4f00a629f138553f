"""A tiny study: identical on 1 and 2 joblib workers and on a Dask LocalCluster; resumable."""

import dataclasses
import json
import math
from pathlib import Path

import pytest

from trailblazer.note.study.register import primary_point
from trailblazer.note.study.runner import StudySettings, evaluate_points

# short runs (250 000 -> 200 000 ft), tiny batches and a coarse afterbody mesh: seconds
SETTINGS = dict(floor_ft=200000.0, step_s=0.004, batch_size=2, afterbody_mesh=(24, 12),
                engine_rtol=1e-6, engine_floor_ft=200000.0)


def _points():
    a = primary_point()
    b = dict(a, cn_reading="ratio", damping_length="base_diameter")
    c = dict(a, **{"cn_deficit_offset.model2": 5.0})   # model 1 runs shared with a
    return [a, b, c]


def _numbers(result):
    return [[sorted(runs[r].items()) for r in sorted(runs)] for runs in result["runs"]]


def _same(x, y):
    """Equal, NaN equal to NaN (bitwise identity of the floats is what the test asks)."""
    if isinstance(x, float) and isinstance(y, float):
        return x == y or (math.isnan(x) and math.isnan(y))
    if isinstance(x, (list, tuple)):
        return len(x) == len(y) and all(_same(a, b) for a, b in zip(x, y, strict=True))
    return x == y


@pytest.fixture(scope="module")
def one_worker():
    return evaluate_points(_points(), StudySettings(**SETTINGS), workers=1, progress=False)


def test_duplicate_runs_are_run_once(one_worker):
    assert one_worker["n_runs"] == 7          # 3 + 3 + the changed model 2 run
    assert one_worker["run_keys"][0][("model1", True)] == one_worker["run_keys"][2][
        ("model1", True)]


def test_two_workers_give_identical_numbers(one_worker):
    two = evaluate_points(_points(), StudySettings(**SETTINGS), workers=2, progress=False)
    assert _same(_numbers(two), _numbers(one_worker))
    assert two["afterbody"] == one_worker["afterbody"]


def test_dask_local_cluster_gives_identical_numbers(one_worker):
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        result = evaluate_points(_points(), StudySettings(**SETTINGS),
                                 scheduler=cluster.scheduler_address, progress=False)
    assert _same(_numbers(result), _numbers(one_worker))


def test_interrupted_study_resumes_from_the_cache(tmp_path, one_worker):
    """A study whose last batch was lost recomputes that batch only, with the same numbers."""
    settings = StudySettings(**SETTINGS, cache_dir=tmp_path)
    first = evaluate_points(_points(), settings, workers=1, progress=False)
    assert first["n_computed"] == 7
    files = sorted(tmp_path.glob("*.json"), key=lambda p: p.stat().st_mtime)
    motion = [f for f in files if '"envelope_max_deg_80kft"' in f.read_text()]
    motion[-1].unlink()                         # the batch written last: "interrupted"
    again = evaluate_points(_points(), settings, workers=1, progress=False)
    assert 0 < again["n_computed"] <= SETTINGS["batch_size"]
    assert _same(_numbers(again), _numbers(one_worker))
    done = evaluate_points(_points(), settings, workers=1, progress=False)
    assert done["n_computed"] == 0 and _same(_numbers(done), _numbers(one_worker))


def test_known_runs_are_not_rerun(one_worker):
    result = evaluate_points(_points()[:2], StudySettings(**SETTINGS), workers=1,
                             progress=False, known=one_worker["outputs"])
    assert result["n_computed"] == 0
    assert _same(_numbers(result), _numbers(one_worker)[:2])


def test_runs_of_a_point_change_with_its_reading(one_worker):
    """Reading CN as theory / 1.5 raises the normal force: the speed at 200 000 ft differs
    only through drag (CA unchanged), the largest angle is the start in both."""
    runs = one_worker["runs"]
    a, b = runs[0][("model1", True)], runs[1][("model1", True)]
    assert a["max_total_alpha_deg"] == pytest.approx(15.0, abs=0.01)
    assert b["max_total_alpha_deg"] == pytest.approx(15.0, abs=0.01)
    assert a["final_altitude_ft"] == b["final_altitude_ft"] == pytest.approx(200000.0)


# --- the cache: keyed by inputs, sources and data; atomic; unreadable entries recomputed ----

def _clear_caches():
    """Forget every functools cache of the package (the data loaders' and the tables')."""
    import sys

    for name, module in list(sys.modules.items()):
        if name.startswith("trailblazer."):
            for value in list(vars(module).values()):
                if callable(getattr(value, "cache_clear", None)):
                    value.cache_clear()


@pytest.fixture(scope="module")
def filled_cache(tmp_path_factory):
    """A cache filled by the three points, and what that evaluation returned."""
    folder = tmp_path_factory.mktemp("study-cache")
    first = evaluate_points(_points(), StudySettings(**SETTINGS, cache_dir=folder), workers=1,
                            progress=False)
    return folder, first


def _copy_cache(filled_cache, tmp_path):
    import shutil

    folder = tmp_path / "cache"
    shutil.copytree(filled_cache[0], folder)
    return folder


def test_cache_has_one_entry_per_run_and_geometry_and_no_version_string(filled_cache):
    folder, first = filled_cache
    assert first["n_computed"] == 7 and first["n_afterbody_computed"] == 1
    assert len(list(folder.glob("motion-*.json"))) == 7
    assert len(list(folder.glob("afterbody-*.json"))) == 1
    assert not list(folder.glob("*.tmp")) and not list(folder.glob(".*.tmp"))
    import trailblazer.note.study.runner as runner

    assert not hasattr(runner, "_VERSION")


def test_changed_output_function_recomputes_every_run_and_no_geometry(filled_cache, tmp_path,
                                                                      monkeypatch):
    """One line of ``run_outputs`` changed (max_q doubled, the review's Y20): the source
    hash of ``note/study/outputs.py`` changes the key of every motion entry, and the new
    values are those of the changed function."""
    from trailblazer.note.study import motion_task
    from trailblazer.publish import provenance

    folder = _copy_cache(filled_cache, tmp_path)
    outputs_py = (provenance.PACKAGE_DIR / "note" / "study" / "outputs.py").resolve()
    text = outputs_py.read_bytes()
    edited = text.replace(b'"max_q_lbf_ft2": float(q[i_q]) if',
                          b'"max_q_lbf_ft2": 2.0 * float(q[i_q]) if')
    assert edited != text, "the line the test edits is not in outputs.py any more"
    real_digest = provenance.file_digest
    monkeypatch.setattr(provenance, "file_digest", lambda path: (
        __import__("hashlib").sha256(edited).hexdigest() if Path(path).resolve() == outputs_py
        else real_digest(path)))
    real_outputs = motion_task.run_outputs
    monkeypatch.setattr(motion_task, "run_outputs", lambda rec, thresholds: dict(
        real_outputs(rec, thresholds),
        max_q_lbf_ft2=2.0 * real_outputs(rec, thresholds)["max_q_lbf_ft2"]))
    again = evaluate_points(_points(), StudySettings(**SETTINGS, cache_dir=folder), workers=1,
                            progress=False)
    assert again["n_computed"] == 7 and again["n_afterbody_computed"] == 0
    old = filled_cache[1]["outputs"]
    for key, values in again["outputs"].items():
        assert values["max_q_lbf_ft2"] == pytest.approx(2.0 * old[key]["max_q_lbf_ft2"],
                                                        rel=1e-12)
    assert len(list(folder.glob("motion-*.json"))) == 14      # the old entries stay


def test_changed_afterbody_value_recomputes_the_geometry_and_only_changed_runs(
        filled_cache, tmp_path, monkeypatch):
    """Antenna wall thickness 0.02 -> 0.01 in ``data/afterbodies.csv`` (the review's Y21):
    the afterbody entry is recomputed, and exactly the runs whose inputs it changes (only
    model 1 flies with the antenna, and its 0-30 deg table does not see the lip's wall, so
    none); every run comes from the cache."""
    import shutil

    from trailblazer.note import data

    folder = _copy_cache(filled_cache, tmp_path)
    copy = tmp_path / "data"
    shutil.copytree(data.DATA_DIR, copy)
    csv = copy / "afterbodies.csv"
    lines = csv.read_text().splitlines(keepends=True)
    hits = [i for i, line in enumerate(lines)
            if line.startswith("antenna.wall_thickness_over_base_diameter,")]
    assert len(hits) == 1
    cells = lines[hits[0]].split(",")
    assert float(cells[1]) == pytest.approx(0.02)
    cells[1] = "0.01"
    lines[hits[0]] = ",".join(cells)
    csv.write_text("".join(lines))
    monkeypatch.setattr(data, "DATA_DIR", copy)
    _clear_caches()
    try:
        again = evaluate_points(_points(), StudySettings(**SETTINGS, cache_dir=folder),
                                workers=1, progress=False)
    finally:
        monkeypatch.undo()
        _clear_caches()
    first = filled_cache[1]
    changed = {k for keys in again["run_keys"] for k in keys.values()} - set(first["outputs"])
    model1 = {keys[run] for keys in again["run_keys"] for run in keys if run[0] == "model1"}
    model2 = {keys[run] for keys in again["run_keys"] for run in keys if run[0] == "model2"}
    assert changed <= model1 and not (model2 - set(first["outputs"]))
    assert again["n_computed"] == len(changed)
    assert again["n_afterbody_computed"] == 1
    assert again["afterbody"][0] != first["afterbody"][0]


def test_truncated_cache_entry_is_recomputed_with_a_warning_naming_it(filled_cache, tmp_path):
    from trailblazer.note.study.runner import CacheWarning

    folder = _copy_cache(filled_cache, tmp_path)
    entry = sorted(folder.glob("motion-*.json"))[0]
    entry.write_bytes(entry.read_bytes()[: len(entry.read_bytes()) // 2])
    (folder / "leftover.tmp").write_text("{")
    with pytest.warns(CacheWarning, match=entry.name):
        again = evaluate_points(_points(), StudySettings(**SETTINGS, cache_dir=folder),
                                workers=1, progress=False)
    assert again["n_computed"] == 1 and again["n_afterbody_computed"] == 0
    assert _same(_numbers(again), _numbers(filled_cache[1]))
    json.loads(entry.read_text())                 # rewritten whole


def test_tasks_open_only_data_files_their_cache_key_hashes():
    """What a task opens while it runs (audit hook, caches cleared first) is among the data
    files its key hashes (the static scan of its modules)."""
    from dataclasses import replace

    from trailblazer.note import data
    from trailblazer.note.study import runner, trajectories
    from trailblazer.publish.provenance import FileRecorder

    case = trajectories.batch_case(primary_point(), "model2", True)
    name = case.atmosphere.name
    motion = ("motion", [name], [("k", replace(case, atmosphere=None))],
              (SETTINGS["step_s"], 100000.0, 0.01), 200000.0, runner.onset_thresholds_deg())
    geometry = ("afterbody", "cone", 0.8, (12, 6))
    for task, module in ((motion, "motion"), (geometry, "afterbody")):
        _clear_caches()
        with FileRecorder([data.DATA_DIR]) as recorder:
            _, read = runner._run_task(task)
        keyed = set(runner.task_provenance(runner.TASK_MODULES[module])["data"])
        assert read, f"the {module} task read no data file: the recorder saw nothing"
        assert {p.name for p in recorder.files} == set(read)
        assert set(read) <= keyed, f"{module} task read {set(read) - keyed} unkeyed"
    assert "afterbodies.csv" not in runner.task_provenance(runner.TASK_MODULES["motion"])[
        "data"]


# --- one study per cache; the same study on local workers and on a Dask scheduler ------------

def test_second_study_on_one_cache_is_refused_naming_the_first(tmp_path):
    import subprocess
    import sys

    from trailblazer.note.study.execute import run_study
    from trailblazer.publish.lock import DirectoryLocked

    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time\n"
         "from trailblazer.publish.lock import directory_lock\n"
         "with directory_lock(sys.argv[1], 'study'):\n"
         "    print('locked', flush=True)\n    time.sleep(600)\n", str(tmp_path)],
        stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        with pytest.raises(DirectoryLocked, match=f"study directory .* PID {holder.pid}"):
            run_study(1, settings=StudySettings(**SETTINGS, cache_dir=tmp_path),
                      progress=False)
    finally:
        holder.kill()
        holder.wait()


def _numbers_of(value, path="result"):
    """Every number of a stored study result, by its path in the JSON."""
    if isinstance(value, dict):
        out = {}
        for key, item in value.items():
            out.update(_numbers_of(item, f"{path}.{key}"))
        return out
    if isinstance(value, list):
        out = {}
        for i, item in enumerate(value):
            out.update(_numbers_of(item, f"{path}[{i}]"))
        return out
    return {path: value}


def test_study_on_local_workers_and_on_a_dask_scheduler_stores_the_same_numbers():
    """The whole small study (one at a time and Morris) twice: two joblib workers, then a
    Dask scheduler with two workers on 127.0.0.1. Every stored number agrees, the Morris
    confidence intervals included (SALib's bootstrap is seeded from the study's seed);
    only the wall time differs."""
    from dask.distributed import LocalCluster

    from trailblazer.note.study.execute import run_study

    settings = StudySettings(**SETTINGS)
    kwargs = dict(seed=5, settings=settings, progress=False, sobol=False, factorial=False)
    local = run_study(1, workers=2, **kwargs)
    with LocalCluster(host="127.0.0.1", n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        dask = run_study(1, scheduler=cluster.scheduler_address, **kwargs)
    a, b = _numbers_of(local), _numbers_of(dask)
    assert set(a) == set(b)
    conf = [k for k in a if ".mu_star_conf." in k]
    assert conf and any(a[k] for k in conf), "no Morris confidence interval to compare"
    differ = [k for k in a if k != "result.seconds" and not _same(a[k], b[k])]
    assert differ == [], differ[:10]


def test_a_motion_task_gives_its_runs_one_atmosphere_object_per_reading(monkeypatch):
    # run_batch samples every distinct atmosphere object on its grid (9 001 nodes in
    # Python), so runs of one reading must share one object: 30 objects for 30 runs made
    # the study four times slower per run
    from trailblazer.note.study import motion_task

    seen = []
    monkeypatch.setattr(motion_task, "run_batch",
                        lambda cases, **kw: seen.append(cases) or [None] * len(cases))
    monkeypatch.setattr(motion_task, "run_outputs", lambda rec, thresholds: {})
    names = ["ardc1959", "us1976", "ardc1959", "ardc1959", "us1976"]
    items = [(f"run{i}", _FakeCase()) for i in range(len(names))]
    motion_task.motion_task(names, items, (0.004, 40000.0, 0.016), 40000.0, (10.0,))
    atmospheres = [case.atmosphere for case in seen[0]]
    assert len({id(a) for a in atmospheres}) == 2
    assert [a.name for a in atmospheres] == names


@dataclasses.dataclass(frozen=True)
class _FakeCase:
    atmosphere: object = None
