"""A recording read by the mcap package alone (not robot/files/recording.py), for the tests that judge
what the supervisor recorded."""
import json
from pathlib import Path

import numpy as np


def recorded_decisions(out: Path, images: bool = False) -> list[dict]:
    """Every /pta/decision message of ``out``/record/rec-*.mcap, in order, read by the mcap package
    alone; each with the ``obstacles`` of its frame's /pta/segments message and (``images``) its
    frame decoded by cv2 as ``image``."""
    import base64

    import cv2
    from mcap.reader import make_reader

    got = []
    for f in sorted((out / "record").glob("rec-*.mcap")):
        with open(f, "rb") as fh:
            msgs = [(ch.topic, m.sequence, json.loads(m.data)) for _, ch, m in make_reader(fh).iter_messages()]
        segs = {o["frame"]: o for t, _, o in msgs if t == "/pta/segments"}
        pics = {n: o for t, n, o in msgs if t == "/camera/image"}
        for t, _, o in msgs:
            if t == "/pta/decision":
                o["obstacles"] = segs[o["frame"]]["obstacles"] if o["frame"] in segs else None
                if images and o["frame"] in pics:
                    o["image"] = cv2.imdecode(np.frombuffer(base64.b64decode(pics[o["frame"]]["data"]), np.uint8),
                                              cv2.IMREAD_COLOR)
                got.append(o)
    return got
