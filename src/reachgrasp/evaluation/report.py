"""Tables, plots and report.md of a paper study (:func:`~reachgrasp.evaluation.paper.run_paper`).

:func:`summarise` turns the rows into typed table rows (:class:`Fig4Cell`, :class:`PickCell`,
:class:`CrowdedCell`) with the paper's figures beside ours; :func:`write_report` writes
``report.md``, ``fig4.png``, ``picks.png`` and the raw ``paper.json`` (atomically, with a
format version) into a directory. Fractions are in [0, 1]; times in seconds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from reachgrasp.evaluation.paper import PAPER, PAPER_NAME, PaperResult
from reachgrasp.evaluation.picks import mean_or_nan
from reachgrasp.fileio import atomic_write
from reachgrasp.grasping.results import write_json_atomic

__all__ = ["FORMAT", "FORMAT_VERSION", "Fig4Cell", "PickCell", "CrowdedCell", "Summary",
           "summarise", "write_report", "ROBOT_NAMES"]

FORMAT = "reachgrasp-paper-study"
FORMAT_VERSION = 1
ROBOT_NAMES = {"fetch": "Fetch", "staubli_barrett": "Staubli-Barrett"}


@dataclass(frozen=True)
class Fig4Cell:
    """Fig. 4 at one (robot, method, steps): means over the scenes."""

    robot: str
    method: str
    steps: int
    runs: int
    reachable: float
    useful: float
    force_closure: float
    plan_seconds_median: float
    paper_reachable: float | None


@dataclass(frozen=True)
class PickCell:
    """Section V-B for one (robot, method): ``success``: share of scenes with a valid path;
    ``attempts``: mean plan attempts over those scenes; ``lift_hand`` / ``lift_arm``: lift
    success of the first valid grasp at level (a) / (b) over those scenes; attempt times
    over every attempt."""

    robot: str
    method: str
    runs: int
    success: float
    attempts: float
    lift_hand: float
    lift_arm: float
    attempt_ms_median: float
    attempt_ms_p90: float
    lift_wall_median: float
    plan_seconds_median: float
    paper_attempts: float | None
    paper_lift: float | None


@dataclass(frozen=True)
class CrowdedCell:
    """Tables II/III for one (robot, method, steps): ``success``: share of trials where a
    grasp planned and the arm lifted the object (level b); ``success_hand``: the same with
    the hand-level lift (a); ``plan_seconds``: mean grasp planning time; ``total_seconds``:
    mean time of grasp planning, plan attempts and lifts."""

    robot: str
    method: str
    steps: int
    trials: int
    success: float
    success_hand: float
    planned: float
    attempts: float
    plan_seconds: float
    total_seconds: float
    paper_success: float | None
    paper_seconds: float | None


@dataclass(frozen=True)
class Summary:
    fig4: list[Fig4Cell]
    picks: list[PickCell]
    crowded: list[CrowdedCell]


def _groups(rows: Sequence, keys: tuple[str, ...]) -> dict[tuple, list]:
    out: dict[tuple, list] = {}
    for r in rows:
        out.setdefault(tuple(getattr(r, k) for k in keys), []).append(r)
    return out


def _rate(values) -> float:
    v = [bool(x) for x in values if x is not None]
    return float(np.mean(v)) if v else float("nan")


def summarise(res: PaperResult) -> Summary:
    """The tables of a study."""
    fig4 = []
    for (robot, label, steps), rs in _groups(res.fig4, ("robot", "method", "steps")).items():
        paper = PAPER["fig4"].get(robot, {}).get(label) if steps == 10000 else None
        fig4.append(Fig4Cell(robot, label, steps, len(rs),
                             float(np.mean([r.reachable for r in rs])),
                             float(np.mean([r.useful for r in rs])),
                             float(np.mean([r.force_closure for r in rs])),
                             float(np.median([r.plan_seconds for r in rs])), paper))
    picks = []
    for (robot, label), rs in _groups(res.picks, ("robot", "method")).items():
        ok = [r for r in rs if r.planned]
        ms = 1e3 * np.array([t for r in rs for t in r.attempt_seconds] or [np.nan])
        walls = [w for r in rs for w in r.lift_wall_seconds] or [np.nan]
        name = PAPER_NAME.get(label)
        picks.append(PickCell(
            robot, label, len(rs), len(ok) / len(rs),
            mean_or_nan(r.attempts for r in ok), _rate(r.lift_hand for r in ok),
            _rate(r.lift_arm for r in ok), float(np.median(ms)), float(np.percentile(ms, 90)),
            float(np.median(walls)), float(np.median([r.plan_seconds for r in rs])),
            PAPER["attempts"].get(robot, {}).get(name), PAPER["lift"].get(robot, {}).get(name)))
    crowded = []
    # the paper's runs by role: the study's shortest crowded run is its 10K, the longest its 40K
    distinct = sorted({s for _, s in res.config.crowded_runs})
    role = {s: 10000 if s == distinct[0] else 40000 for s in distinct}
    for (robot, label, steps), rs in _groups(res.crowded, ("robot", "method", "steps")).items():
        paper = PAPER["crowded"].get(robot, {}).get((PAPER_NAME.get(label), role.get(steps)))
        ok = [r for r in rs if r.planned]
        crowded.append(CrowdedCell(
            robot, label, steps, len(rs), float(np.mean([bool(r.lift_arm) for r in rs])),
            float(np.mean([bool(r.lift_hand) for r in rs])), len(ok) / len(rs),
            mean_or_nan(r.attempts for r in ok), float(np.mean([r.plan_seconds for r in rs])),
            float(np.mean([r.total_seconds for r in rs])),
            None if paper is None else paper[0], None if paper is None else paper[1]))
    return Summary(fig4, picks, crowded)


def _f(x: float | None, digits: int = 2) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}f}"


def _paper_label(label: str) -> str:
    return {"SA-Ours+obstacles": "SA-Ours (paper's: obstacles embedded, planner's order)",
            "SA-Ours+obst useful": "SA-Ours, useful selection (reachgrasp's default)",
            "SA-Ours+obst pickable": "SA-Ours, useful selection with a clear approach, "
                                     "proven by a lift (reachgrasp's default for picks)"
            }.get(label, label)


def _plot_fig4(cells: list[Fig4Cell], robots: list[str], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps = sorted({c.steps for c in cells})
    fig, axes = plt.subplots(2, len(robots), figsize=(6 * len(robots), 8), squeeze=False)
    for row, (key, text) in zip(axes, [("reachable", "reachable (truth IK)"),
                                       ("useful", "useful (IK and force closure)")],
                                strict=True):
        for ax, robot in zip(row, robots, strict=True):
            for label in dict.fromkeys(c.method for c in cells if c.robot == robot):
                pts = sorted((c.steps, getattr(c, key)) for c in cells
                             if c.robot == robot and c.method == label)
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
            ax.set_xscale("log")
            ax.set_xticks(steps, [f"{s:,}" for s in steps])
            ax.minorticks_off()
            ax.set_ylim(0, 1.02)
            ax.set_xlabel("annealing steps")
            ax.set_ylabel(f"fraction of returned grasps {text}")
            ax.set_title(ROBOT_NAMES.get(robot, robot))
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _plot_picks(cells: list[PickCell], robots: list[str], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    labels = list(dict.fromkeys(c.method for c in cells))
    x = np.arange(len(robots))
    w = 0.8 / max(1, len(labels))
    for k, label in enumerate(labels):
        by = {c.robot: c for c in cells if c.method == label}
        att = [by[r].attempts if r in by else np.nan for r in robots]
        lift = [by[r].lift_hand if r in by else np.nan for r in robots]
        axes[0].bar(x + k * w, att, w, label=label)
        axes[1].bar(x + k * w, lift, w, label=label)
    for ax, title in zip(axes, ["mean plan attempts to the first valid grasp",
                                "lift success of the first valid grasp (hand, level a)"],
                         strict=True):
        ax.set_xticks(x + w * (len(labels) - 1) / 2,
                      [ROBOT_NAMES.get(r, r) for r in robots])
        ax.set_title(title)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=8)
    axes[1].set_ylim(0, 1.05)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _markdown(res: PaperResult, s: Summary, pictures: dict[str, str], command: str) -> str:
    cfg = res.config
    L = [f"# reachgrasp: the paper's evaluation{' (quick)' if cfg.quick else ''}", ""]
    if command:
        L += [f"Command: `{command}`", ""]
    if cfg.grid is not None:
        L += [f"Every scene's map: `{cfg.grid}` (not the paper's grids).", ""]
    order = sorted(res.seconds, key=lambda k: k == "total")  # the total last
    secs = ", ".join(f"{k} {res.seconds[k]:.0f} s" for k in order)
    L += [f"Wall time: {secs}.", "",
          "Paper: Akinola et al., *Workspace Aware Online Grasp Planning*, IROS 2018 "
          "(Fig. 4, section V-B, Tables II/III). Paper figures in brackets or their own "
          "column; '-' where the paper gives none.", ""]
    if s.fig4:
        L += ["## Fig. 4: reachable and useful fraction against steps", "",
              f"{len({r.scene for r in res.fig4})} scenes, 20 grasps per run, every grasp "
              "checked by collision-aware IK in the full scene. Useful: reachable and in 6-D "
              "force closure.", "", "![Fig. 4](fig4.png)", "",
              "| robot | method | steps | runs | reachable (paper) | useful | force closure "
              "| plan s (median) |", "|---|---|---|---|---|---|---|---|"]
        for c in s.fig4:
            L.append(f"| {ROBOT_NAMES.get(c.robot, c.robot)} | {c.method} | {c.steps:,} | "
                     f"{c.runs} | {_f(c.reachable, 3)} ({_f(c.paper_reachable, 3)}) | "
                     f"{_f(c.useful, 3)} | {_f(c.force_closure, 3)} | "
                     f"{_f(c.plan_seconds_median)} |")
        L.append("")
    if s.picks:
        L += ["## Section V-B: plan attempts and lift success", "",
              f"{len({r.scene for r in res.picks})} scenes, {cfg.vb_steps:,} steps; grasps "
              "tried in the returned order by the motion planner (OMPL RRT-Connect, "
              f"{cfg.time_limit:g} s per attempt) from the ready pose; the first valid grasp "
              "lifted by the hand alone (a, the paper's test) and by the arm along its "
              "path (b), soft-finger contacts at mu 1.0.", "", "![V-B](picks.png)", "",
              "| robot | method | scenes | with a valid grasp | plan attempts (paper) "
              "| lift (a) hand (paper) | lift (b) arm | attempt ms median / p90 "
              "| lift wall s |", "|---|---|---|---|---|---|---|---|---|"]
        for pc in s.picks:
            L.append(f"| {ROBOT_NAMES.get(pc.robot, pc.robot)} | {_paper_label(pc.method)} | "
                     f"{pc.runs} | {_f(pc.success)} | {_f(pc.attempts)} "
                     f"({_f(pc.paper_attempts)}) | {_f(pc.lift_hand)} ({_f(pc.paper_lift)}) | "
                     f"{_f(pc.lift_arm)} | {_f(pc.attempt_ms_median, 1)} / "
                     f"{_f(pc.attempt_ms_p90, 1)} | {_f(pc.lift_wall_median)} |")
        L.append("")
    if s.crowded:
        L += ["## Tables II/III: crowded scenes", "",
              "Trials per robot (seeds base + trial): " + ", ".join(
                  f"{ROBOT_NAMES.get(r, r)} {cfg.trials(r)}" for r in cfg.robots) + ". "
              "Success: a grasp plans and the arm lifts the object (level b); the paper's "
              "success is on the real robot. Times: grasp planning (the paper's 'mean grasp "
              "planning time') and the whole trial with plan attempts and lifts.", "",
              "| robot | method | steps | trials | success (paper) | success, hand lift (a) "
              "| a grasp planned | plan attempts | planning s (paper) | trial s |",
              "|---|---|---|---|---|---|---|---|---|---|"]
        for cc in s.crowded:
            L.append(f"| {ROBOT_NAMES.get(cc.robot, cc.robot)} | {_paper_label(cc.method)} | "
                     f"{cc.steps:,} | {cc.trials} | {_f(cc.success)} ({_f(cc.paper_success)}) | "
                     f"{_f(cc.success_hand)} | {_f(cc.planned)} | {_f(cc.attempts)} | "
                     f"{_f(cc.plan_seconds)} ({_f(cc.paper_seconds)}) | "
                     f"{_f(cc.total_seconds)} |")
        L.append("")
        for scene, png in pictures.items():
            L += [f"Top SA-Ours grasp in `{scene}` (trial 0): ![{scene}]({png})", ""]
    L += ["Raw rows: `paper.json`.", ""]
    return "\n".join(L)


def _write_text(path: Path, text: str) -> None:
    with atomic_write(path, "w", what="report") as fh:
        fh.write(text)


def write_report(res: PaperResult, out_dir: str | Path, pictures: dict[str, str] | None = None,
                 command: str = "") -> Summary:
    """Write report.md, fig4.png, picks.png and paper.json into ``out_dir``; ``pictures``:
    scene name -> PNG file name in ``out_dir`` to show under the crowded tables."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    s = summarise(res)
    robots = list(res.config.robots)
    if s.fig4:
        _plot_fig4(s.fig4, [r for r in robots if any(c.robot == r for c in s.fig4)],
                   out / "fig4.png")
    if s.picks:
        _plot_picks(s.picks, [r for r in robots if any(c.robot == r for c in s.picks)],
                    out / "picks.png")
    raw = {"format": FORMAT, "format_version": FORMAT_VERSION, **res.to_dict(),
           "summary": {"fig4": [asdict(c) for c in s.fig4],
                       "picks": [asdict(c) for c in s.picks],
                       "crowded": [asdict(c) for c in s.crowded]}}
    write_json_atomic(out / "paper.json", _finite(raw))
    _write_text(out / "report.md", _markdown(res, s, pictures or {}, command))
    return s


def _finite(x):
    """JSON-safe copy: NaN and infinities as None."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    return x

