"""numba compile events: the recorder's rows and the progress bar."""

import io

import numba
import numpy as np

from reachgrasp.jit_events import CompileProgress, CompileRecorder


def _kernels():
    """Fresh (uncached) dispatchers, so that every call below compiles."""

    @numba.njit
    def inner(x):
        return x + 1

    @numba.njit
    def outer(x):
        return inner(x) * 2

    return inner, outer


def test_recorder_rows_nest_callees_and_split_self_time():
    inner, outer = _kernels()
    with CompileRecorder() as rec:
        assert outer(1.5) == 5.0
        assert outer(np.int64(1)) == 4
        assert outer(2.5) == 7.0  # already compiled: no row
    names = [(r.name.rsplit(".", 1)[1], r.signature, r.depth) for r in rec.rows]
    assert names == [("inner", "(float64)", 1), ("outer", "(float64)", 0),
                     ("inner", "(int64)", 1), ("outer", "(int64)", 0)]
    for child, parent in ((rec.rows[0], rec.rows[1]), (rec.rows[2], rec.rows[3])):
        assert [c.rsplit(".", 1)[1] for c in parent.callees] == ["inner"]
        assert parent.seconds >= child.seconds > 0
        assert abs(parent.self_seconds - (parent.seconds - child.seconds)) < 1e-9
        assert parent.cpu_seconds >= parent.self_cpu_seconds >= 0
    with CompileRecorder() as again:
        outer(3.5)
    assert again.rows == []


def test_progress_bar_shows_each_compilation_and_nothing_when_none():
    inner, outer = _kernels()
    quiet = io.StringIO()
    with CompileProgress(file=quiet) as bar:
        pass
    assert quiet.getvalue() == "" and bar.count == 0
    out = io.StringIO()
    with CompileProgress("compiling", file=out) as bar:
        outer(1.5)
        bar.note("a note")
    assert [n.rsplit(".", 1)[1] for n in bar.names] == ["outer", "inner"]  # in start order
    text = out.getvalue()
    assert "compiling" in text and "2kernel" in text and "a note" in text
    quiet = io.StringIO()
    with CompileProgress(file=quiet):
        outer(2.5)  # compiled above: nothing to show
    assert quiet.getvalue() == ""
