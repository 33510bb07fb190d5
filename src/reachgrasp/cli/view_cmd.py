"""``reachgrasp view``: the scene, the grasps and the arm in the browser, or as a PNG.

Examples::

    reachgrasp view --scene fetch/crowded --grasps grasps.json            # prints the URL
    reachgrasp view --grasps grasps.json --execution run.json --map fetch-paper
    reachgrasp view --grasps bare.json --select 3 --screenshot grasp3.png  # headless PNG

The server binds 127.0.0.1 unless ``--host`` says otherwise. Ctrl-C stops it.
"""

from __future__ import annotations

import sys
import time

from reachgrasp.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("view", help="3-D view of a scene and its grasps in the browser",
                       description=__doc__.split("\n\n")[0])
    p.add_argument("--scene", default=None,
                   help="scene file or bundled name (default: the scene named in --grasps)")
    p.add_argument("--grasps", default=None, help="grasps.json from 'reachgrasp plan'")
    p.add_argument("--object", default=None,
                   help="object spec of a bare grasps file (default: told from its object name)")
    p.add_argument("--execution", default=None, help="run.json from 'reachgrasp execute'")
    p.add_argument("--map", default=None,
                   help="reachability map (.reach file or grid preset) to show a slice of")
    p.add_argument("--select", type=int, default=0, help="grasp selected at start (default 0)")
    p.add_argument("--screenshot", metavar="PNG", default=None,
                   help="render headless to this PNG and exit (needs Chromium)")
    p.add_argument("--width", type=int, default=1024, help="screenshot width (px)")
    p.add_argument("--height", type=int, default=768, help="screenshot height (px)")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8080,
                   help="port (default 8080; the next free one if taken)")
    p.set_defaults(func=cmd_view)


def _recorded_scene(grasps) -> str | None:
    """The scene of a grasps file: its recorded scene file when that still exists, else
    its scene name (a bundled scene)."""
    from pathlib import Path

    if grasps.scene_file and Path(grasps.scene_file).is_file():
        return grasps.scene_file
    return grasps.scene


def _load(args):
    """The :class:`SceneView` the arguments describe."""
    from reachgrasp.viewers.records import read_execution, read_grasps
    from reachgrasp.viewers.scene_view import build_view

    grasps = read_grasps(args.grasps) if args.grasps else None
    scene_name = args.scene or (_recorded_scene(grasps) if grasps is not None else None)
    if scene_name is None and grasps is None:
        raise InputError("view needs --grasps or --scene")
    scene = None
    if scene_name is not None:
        from reachgrasp.workspace.scene import load_scene

        scene = load_scene(scene_name)
        if scene.base is not None:  # a free base: seen from the base pose plan chose
            from reachgrasp.cli.base_cmd import view_at_base

            scene, raw = view_at_base(scene, args.grasps)
            grasps = read_grasps(raw)
    if scene is not None and args.object:
        raise InputError("--object applies to a bare grasps file, not with a scene")
    ex = read_execution(args.execution) if args.execution else None
    view = build_view(scene, grasps, ex, reach_map=args.map, object_spec=args.object)
    if view.n_grasps and not (0 <= args.select < view.n_grasps):
        raise InputError(f"--select {args.select} out of range (the file has "
                         f"{view.n_grasps} grasps)")
    return view


def cmd_view(args) -> int:
    t0 = time.perf_counter()
    if args.width < 16 or args.height < 16 or args.width > 4096 or args.height > 4096:
        raise InputError("--width and --height must be 16..4096 pixels")
    view = _load(args)
    select = args.select if view.n_grasps else None
    if args.screenshot:
        from reachgrasp.viewers.headless import SceneRenderer

        with SceneRenderer(args.width, args.height) as r:
            out = r.render(view, select, args.screenshot)
        print(f"{view.title}: grasp {select} -> {out} ({time.perf_counter() - t0:.1f} s)")
        return 0
    from reachgrasp.viewers.viser_app import ViewApp

    app = ViewApp(view, host=args.host, port=args.port, select=select)
    print(f"{view.title}: {view.n_grasps} grasps; view ready at {app.url} "
          f"({time.perf_counter() - t0:.1f} s; Ctrl-C to stop)", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        print("stopped", file=sys.stderr)
    finally:
        app.close()
    return 0
