"""CLI output paths: special files and symlinks refused, a trailing slash is a folder,
stale temporary files (a kill -9 during a write) removed by the next writer."""

from __future__ import annotations

import os
import signal
import socket
import stat
import subprocess
import sys
import textwrap
import time

import pytest

from reachgrasp.cli import main
from reachgrasp.errors import InputError
from reachgrasp.fileio import (
    _host_tag,
    atomic_write,
    check_output,
    follow_symlinks,
    output_target,
    remove_stale_temps,
)

PLAN = ["plan", "--object", "cylinder:0.03:0.15", "--steps", "60", "--best", "1",
        "--candidates", "2", "--restarts", "0", "--quiet"]


def test_dev_null_is_refused_and_left_alone(capsys):
    assert main([*PLAN, "-o", "/dev/null"]) == 2
    assert "character device, not a regular file" in capsys.readouterr().err
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_a_fifo_and_a_socket_are_refused(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="FIFO"):
        check_output(fifo)
    with pytest.raises(InputError, match="FIFO"), atomic_write(fifo, "w") as fh:
        fh.write("x")
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    sock_path = tmp_path / "s.sock"
    s = socket.socket(socket.AF_UNIX)
    s.bind(str(sock_path))
    try:
        with pytest.raises(InputError, match="socket"):
            check_output(sock_path)
    finally:
        s.close()


def test_a_symlink_is_refused_unless_followed(tmp_path, capsys):
    target = tmp_path / "real.json"
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target)
    assert main([*PLAN, "-o", str(link)]) == 2
    assert "symbolic link" in capsys.readouterr().err
    assert link.is_symlink() and target.read_text() == "old"
    assert main([*PLAN, "-o", str(link), "--follow-symlinks"]) == 0
    assert link.is_symlink() and target.read_text().startswith("{")


def test_follow_symlinks_writes_the_final_target(tmp_path):
    target = tmp_path / "t"
    a, b = tmp_path / "a", tmp_path / "b"
    b.symlink_to(target)
    a.symlink_to(b)
    with follow_symlinks(), atomic_write(a, "w") as fh:
        fh.write("new")
    assert a.is_symlink() and b.is_symlink() and target.read_text() == "new"
    loop = tmp_path / "loop"
    loop.symlink_to(loop)
    with pytest.raises(InputError, match="loop"):
        output_target(loop, follow=True)


def test_a_trailing_slash_names_a_folder(tmp_path, capsys):
    out = str(tmp_path / "newname") + "/"
    assert main([*PLAN, "-o", out]) == 2
    assert "names a folder" in capsys.readouterr().err
    assert not (tmp_path / "newname").exists()


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_stale_temp_files_of_dead_writers_are_removed(tmp_path):
    out = tmp_path / "m.reach"
    host = _host_tag().rsplit("-", 1)[0]
    dead = tmp_path / f".m.reach.{host}-{_dead_pid()}.abc123.tmp"
    live = tmp_path / f".m.reach.{host}-{os.getppid()}.def456.tmp"
    other_host = tmp_path / f".m.reach.otherhost-{_dead_pid()}.ghi789.tmp"
    old = tmp_path / ".m.reach.xyz987.tmp"
    young = tmp_path / ".m.reach.young1.tmp"
    unrelated = tmp_path / ".other.file.x.tmp"
    for f in (dead, live, other_host, old, young, unrelated):
        f.write_text("partial")
    os.utime(old, (time.time() - 2 * 86_400,) * 2)
    with atomic_write(out, "wb") as fh:
        fh.write(b"map")
    left = {f.name for f in tmp_path.iterdir()}
    assert dead.name not in left and old.name not in left
    assert {live.name, other_host.name, young.name, unrelated.name, "m.reach"} <= left
    assert remove_stale_temps(out) == []


def test_a_kill_9_during_a_save_leaves_a_temp_the_next_save_removes(tmp_path):
    out = tmp_path / "m.reach"
    code = textwrap.dedent(f"""
        import sys, time
        from reachgrasp.fileio import atomic_write
        with atomic_write({str(out)!r}, "wb") as fh:
            fh.write(b"x" * 1000); fh.flush()
            print("writing", flush=True)
            time.sleep(60)
    """)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "writing"
        temps = [f for f in tmp_path.iterdir() if f.name.endswith(".tmp")]
        assert len(temps) == 1
        remove_stale_temps(out)  # its writer is alive: kept
        assert temps[0].exists()
    finally:
        p.send_signal(signal.SIGKILL)
        p.wait()
    assert temps[0].exists() and not out.exists()
    with atomic_write(out, "wb") as fh:
        fh.write(b"map")
    assert sorted(f.name for f in tmp_path.iterdir()) == ["m.reach"]
