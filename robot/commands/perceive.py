"""`python -m robot perceive (--image F | --world F) [--json] [--png OUT] [--seed N]`.

Unfold, segment and correct one raw frame (paper Sect. 2.2) and print the obstacles.  With
``--world`` the frame is rendered by the simulated camera at the arrangement's start pose
(noise drawn from ``--seed``).  ``--json`` prints docs/design.md's object
``{"obstacles": [{"w", "h", "x", "y", "color"}, ...], "corrected": [[w, x, y], ...]}``;
``--png`` writes the panorama with each segment's box and (w, x, y).
"""
from __future__ import annotations

import json

import numpy as np

from robot.camera import read_frame_file
from robot.files.imagefile import write_image
from robot.perception import Perception, annotate


def add_arguments(parser) -> None:
    src = parser.add_mutually_exclusive_group(required=True)
    src.add_argument("--image", help="a raw camera frame (PNG, JPEG, ...)")
    src.add_argument("--world", help="an arrangement YAML: render its start frame with the simulated camera")
    parser.add_argument("--json", action="store_true", help="print one JSON object (docs/design.md)")
    parser.add_argument("--png", metavar="OUT", help="write the annotated panorama to this PNG")
    parser.add_argument("--seed", type=int, default=0, help="seed of the rendered frame's noise (--world)")


def render_world(path: str, cfg, rng: np.random.Generator) -> np.ndarray:
    """The start frame of an arrangement, rendered with the world's true geometry."""
    from robot.sim.arrangement import load_arrangement
    from robot.sim.omnicam import OmniCamera

    arr = load_arrangement(path, cfg.world)
    return OmniCamera.from_config(cfg).render(arr.obstacles, arr.robot, rng)


def as_json(segs: np.ndarray, corrected: np.ndarray, edges: np.ndarray | None = None) -> dict:
    """docs/design.md's perceive object; with ``edges`` (the correction model reads them) each obstacle
    also carries its sub-pixel top edge and height, ``y_edge`` and ``h_edge``.  ``merged`` is null for a
    segment as found, and k for each part split from the k-th segment that held several obstacles."""
    obstacles = [{"w": int(s["w"]), "h": int(s["h"]), "x": float(s["x"]), "y": int(s["y"]),
                  "color": str(s["color"]), "merged": None if s["merged"] < 0 else int(s["merged"])}
                 for s in segs]
    if edges is not None:
        for ob, (top, height) in zip(obstacles, edges):
            ob["y_edge"], ob["h_edge"] = round(float(top), 3), round(float(height), 3)
    return {"obstacles": obstacles,
            "corrected": [[round(float(w), 3), float(x), round(float(y), 3)] for w, x, y in corrected]}


def run(args, cfg) -> int:
    if args.image is not None:
        raw, source = read_frame_file(args.image), args.image
    else:
        raw, source = render_world(args.world, cfg, np.random.default_rng(args.seed)), args.world
    perception = Perception(cfg)
    segs, edges, corrected = perception.measure(raw, source)
    if args.png:
        write_image(args.png, annotate(perception.panorama(raw, source), segs, corrected))
    if args.json:
        print(json.dumps(as_json(segs, corrected, edges)))
        return 0
    print(f"{source}: {len(segs)} obstacle(s)")
    sub = "" if edges is None else f" {'y edge':>7s} {'h edge':>7s}"
    print(f"{'color':8s} {'w':>5s} {'h':>4s} {'x':>7s} {'y':>4s} {'area':>6s}{sub} | {'w~':>7s} {'y~':>7s}")
    for i, (s, c) in enumerate(zip(segs, corrected)):
        sub = "" if edges is None else f" {edges[i, 0]:7.2f} {edges[i, 1]:7.2f}"
        print(f"{s['color']:8s} {int(s['w']):5d} {int(s['h']):4d} {s['x']:7.1f} {int(s['y']):4d} "
              f"{int(s['area']):6d}{sub} | {c[0]:7.1f} {c[2]:7.1f}")
    return 0
