"""Every example of README.md and docs/*.md runs, and the docs site builds without warnings.

The ```python and ```bash blocks of a page run in order in one temporary folder (the python
blocks in one namespace, the bash blocks with ``bash -euo pipefail`` and this interpreter's
``reachgrasp`` and ``python`` first on the PATH), so a page reads as one session; the
folder's ``docs`` is the repository's, so ``docs/...`` paths read as from a checkout. A marker
comment on the line before a block changes that:

* ``<!-- docs-test: skip, REASON -->``: not run (the README's set-up commands, servers, the
  full-size maps and studies); the reason is required;
* ``<!-- docs-test: needs chromium -->``: run only where headless Chromium is installed.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
MARKER = re.compile(r"^<!--\s*docs-test:\s*(?P<what>.*?)\s*-->$")
FENCE = re.compile(r"^```(?P<lang>[\w+-]*)\s*$")
#: blocks that may be left out; a new skip needs a reason and a place in this count
MAX_SKIPPED = 16


@dataclass(frozen=True)
class Block:
    page: str
    line: int          # 1-based line of the opening fence
    lang: str
    code: str
    marker: str        # "" or the marker's text


def blocks(path: Path) -> list[Block]:
    """The fenced code blocks of a Markdown file, with the marker before each."""
    out: list[Block] = []
    lines = path.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m or not m.group("lang"):
            i += 1
            continue
        start = i
        body = []
        i += 1
        while i < len(lines) and lines[i] != "```":
            body.append(lines[i])
            i += 1
        if i == len(lines):
            raise AssertionError(f"{path.name}:{start + 1}: code block never closed")
        prev = next((lines[j].strip() for j in range(start - 1, -1, -1) if lines[j].strip()),
                    "")
        mk = MARKER.match(prev)
        out.append(Block(path.name, start + 1, m.group("lang"), "\n".join(body) + "\n",
                         mk.group("what") if mk else ""))
        i += 1
    return out


def _chromium() -> bool:
    from reachgrasp.viewers.headless import find_chromium

    return find_chromium() is not None


def runnable(block: Block) -> bool:
    if block.lang not in ("python", "bash"):
        return False
    if block.marker.startswith("skip"):
        return False
    if block.marker == "needs chromium":
        return _chromium()
    if block.marker:
        raise AssertionError(f"{block.page}:{block.line}: unknown marker '{block.marker}'")
    return True


def run_page(path: Path, workdir: Path) -> int:
    """Run the page's blocks in order in ``workdir``; the number run. A failing block raises
    AssertionError naming the page, the line and the output."""
    env = dict(os.environ, MPLBACKEND="Agg",
               PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    namespace: dict = {"__name__": "__docs__"}
    ran = 0
    old = Path.cwd()
    if not (workdir / "docs").exists():  # paths like docs/room.yaml read as from a checkout
        (workdir / "docs").symlink_to(REPO / "docs", target_is_directory=True)
    os.chdir(workdir)
    try:
        for b in blocks(path):
            if not runnable(b):
                continue
            where = f"{b.page}:{b.line}"
            if b.lang == "python":
                try:
                    exec(compile(b.code, where, "exec"), namespace)
                except Exception as exc:
                    raise AssertionError(f"{where}: the python example failed: "
                                         f"{type(exc).__name__}: {exc}") from exc
            else:
                p = subprocess.run(["bash", "-euo", "pipefail", "-c", b.code], cwd=workdir,
                                   env=env, capture_output=True, text=True, timeout=900)
                if p.returncode != 0:
                    raise AssertionError(f"{where}: the bash example exited {p.returncode}:\n"
                                         f"{p.stdout[-2000:]}\n{p.stderr[-3000:]}")
            ran += 1
    finally:
        os.chdir(old)
    return ran


def test_the_markers_are_known_and_skips_are_few_and_explained():
    skipped = []
    for page in PAGES:
        for b in blocks(page):
            if b.marker.startswith("skip"):
                reason = b.marker[len("skip"):].lstrip(" ,:")
                assert len(reason) > 10, f"{b.page}:{b.line}: a skip needs its reason"
                skipped.append(f"{b.page}:{b.line}")
            else:
                assert b.marker in ("", "needs chromium"), f"{b.page}:{b.line}: {b.marker}"
    assert len(skipped) <= MAX_SKIPPED, skipped


def test_a_broken_example_fails(tmp_path):
    """The runner itself: a failing block of either language is reported with its line."""
    page = tmp_path / "page.md"
    page.write_text("text\n\n```python\nx = 1\n```\n\n```bash\ntest -f nothing.txt\n```\n")
    with pytest.raises(AssertionError, match=r"page.md:7: the bash example exited 1"):
        run_page(page, tmp_path)
    page.write_text("```python\nimport reachgrasp as rg\nrg.no_such_function()\n```\n")
    with pytest.raises(AssertionError, match=r"page.md:1: the python example failed"):
        run_page(page, tmp_path)
    page.write_text("<!-- docs-test: skip, not run here for a reason -->\n```bash\nfalse\n```\n"
                    "```json\n{}\n```\n")
    assert run_page(page, tmp_path) == 0


@pytest.mark.parametrize("page", PAGES, ids=[p.name for p in PAGES])
def test_the_examples_of_each_page_run(page, tmp_path):
    run_page(page, tmp_path)


def test_the_site_builds_without_warnings(tmp_path):
    pytest.importorskip("mkdocs", reason="mkdocs not installed (pip install -e '.[docs]')")
    p = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-q",
                        "-f", str(REPO / "mkdocs.yml"), "-d", str(tmp_path / "site")],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert (tmp_path / "site" / "index.html").is_file()
