"""The warm-up's stage runner: order, worker processes, the compile progress bar."""

import io

import pytest

from reachgrasp.jit_events import CompileProgress
from reachgrasp.workspace.warmup import STAGES, Stage, default_jobs, run_stages

_H = "warmup_helpers"
_STAGES = (Stage("a", f"{_H}:stage_a"), Stage("b", f"{_H}:stage_b"),
           Stage("c", f"{_H}:stage_c", ("a", "b")))


@pytest.fixture
def fresh_cache(tmp_path, monkeypatch):
    """An empty numba cache for the probes (inherited by spawned workers)."""
    import numba

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path / "numba"))


@pytest.mark.parametrize("jobs", [1, 2])
def test_stages_run_after_those_they_wait_for(jobs, fresh_cache):
    out = io.StringIO()
    bar = CompileProgress(file=out)
    times = run_stages(_STAGES, jobs=jobs, progress=bar)
    assert set(times) == {"a", "b", "c"} and all(t >= 0.2 for t in times.values())
    # compiled (by the workers, with jobs=2) and shown on the bar; c compiles only itself
    assert sorted(n.rsplit(".", 1)[1] for n in bar.names) == [
        "warmup_probe_a", "warmup_probe_b", "warmup_probe_c"]
    assert "warmup: c ready" in out.getvalue() and "3kernel" in out.getvalue()


def test_independent_stages_run_at_the_same_time(fresh_cache):
    """Two stages that each wait for the other to start finish only in two workers; the
    third, after both, reads their files from the shared directory."""
    stages = (Stage("a", f"{_H}:stage_meet_a"), Stage("b", f"{_H}:stage_meet_b"),
              Stage("c", f"{_H}:stage_c", ("a", "b")))
    assert set(run_stages(stages, jobs=2, progress=False)) == {"a", "b", "c"}


def test_a_failing_stage_raises_its_error(fresh_cache):
    with pytest.raises(RuntimeError, match="on purpose"):
        run_stages((Stage("a", f"{_H}:stage_a"), Stage("x", f"{_H}:stage_fail")), jobs=2,
                   progress=False)


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_stage_waiting_for_an_unknown_one_is_refused(jobs, fresh_cache):
    with pytest.raises(ValueError, match="warm-up stage"):
        run_stages((Stage("c", f"{_H}:stage_c", ("nope",)),), jobs=jobs, progress=False)


def test_the_warmup_stages_are_in_a_runnable_order():
    seen: set[str] = set()
    for st in STAGES:
        assert set(st.after) <= seen
        seen.add(st.name)
    assert 1 <= default_jobs() <= 2
