"""The soak's report (tools/soak/day.py): figures, the table, CSV files and the resources plot."""
from __future__ import annotations

import csv
import json
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from robot.errors import BadInputError
from robot.files.recording import read_recording
from tools.soak.day import BLIND_OR_DEAF, KINDS, SIGTERM_STATES


def _csv(path: Path, rows: list[dict]) -> None:
    if not rows:
        path.write_text("")
        return
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def rss_growth(rows: list[dict], after_s: float = 600.0, min_span_s: float = 1800.0) -> list[dict]:
    """Per process life: the RSS slope (least squares, MB per robot hour) after its first ``after_s``,
    for lives with at least ``min_span_s`` of samples after that."""
    lives = defaultdict(list)
    for r in rows:
        lives[r["life"]].append(r)
    out = []
    for life, rs in sorted(lives.items()):
        pts = [(r["life_s"], r["rss_mb"]) for r in rs if r["life_s"] >= after_s]
        if len(pts) < 3 or pts[-1][0] - pts[0][0] < min_span_s:
            continue
        t, m = np.array(pts).T
        slope = float(np.polyfit(t / 3600.0, m, 1)[0])
        fds = [r["open_files"] for r in rs if r["life_s"] >= after_s]
        th = [r["threads"] for r in rs if r["life_s"] >= after_s]
        out.append({"life": life, "span_h": round((t[-1] - t[0]) / 3600.0, 2), "rss_first_mb": round(m[0], 1),
                    "rss_last_mb": round(m[-1], 1), "mb_per_h": round(slope, 2),
                    "open_files": f"{min(fds)}-{max(fds)}", "threads": f"{min(th)}-{max(th)}"})
    return out


def reference_decisions(cfg, arrangements, seed: int) -> dict:
    """The per-arrangement figure of the same sets: a fresh entrance decision from each start, in this
    process (the rendered frame, perception, ``runs_per_cycle`` runs, the drive policy)."""
    from robot.perception import Perception
    from robot.sim.omnicam import OmniCamera
    from robot.supervisor.loop import supervisor_simulation
    from robot.supervisor.policy import DrivePolicy

    cam = OmniCamera.from_config(cfg)
    perception = Perception(cfg)
    sim = supervisor_simulation(cfg)
    out = {}
    for i, (name, arr) in enumerate(arrangements):
        rng = np.random.default_rng([seed, i])
        frame = cam.render(arr.obstacles, arr.robot, rng)
        _, s0 = perception.perceive(frame, name)
        runs = [sim.run(s0, rng) for _ in range(cfg.supervisor.runs_per_cycle)]
        policy = DrivePolicy(cfg.supervisor, sim.criterion.step_m, sim.criterion.turn_deg)
        out[name] = policy.decide(runs).label
    return out


def build_report(day) -> dict:
    out = day.out
    faults = [f.row() for f in day.faults]
    arrs = day.arr_rows
    res = day.res_rows
    _csv(out / "faults.csv", faults)
    _csv(out / "arrangements.csv", arrs)
    _csv(out / "resources.csv", res)
    # --- decisions against the ground truth, and against the per-arrangement figure of the same sets
    decided = [a for a in arrs if a["decision"] is not None]
    n_ok = sum(a["correct"] for a in decided)
    ref = {}
    if getattr(day.args, "reference", True) and decided:
        names = sorted({a["arrangement"] for a in decided})
        lookup = dict(day.arrangements)
        ref = reference_decisions(day.cfg, [(n, lookup[n]) for n in names], day.args.seed)
    ref_ok = [ref[a["arrangement"]] == a["truth"] for a in decided if a["arrangement"] in ref]
    by_truth = Counter((a["truth"], a["decision"]) for a in arrs)
    # --- faults by kind
    kinds = {}
    for k in KINDS:
        fs = [f for f in faults if f["kind"] == k]
        rec = [f["recover_s"] for f in fs if f["recovered"]]
        stop = [f["stop_cmd_s"] for f in fs if f["stop_cmd_s"] is not None]
        stand = [f["standstill_s"] for f in fs if f["standstill_s"] is not None]
        kinds[k] = {"injected": len(fs), "recovered": sum(f["recovered"] for f in fs),
                    "recover_median_s": round(float(np.median(rec)), 2) if rec else None,
                    "recover_max_s": round(max(rec), 2) if rec else None,
                    "while_moving": sum(f["moving_at_inject"] for f in fs),
                    "stop_max_s": round(max(stop), 2) if stop else None,
                    "standstill_max_s": round(max(stand), 2) if stand else None,
                    "blind_or_deaf": k in BLIND_OR_DEAF}
    blind = [f for f in faults if f["kind"] in BLIND_OR_DEAF]
    late = [f for f in blind if f["stop_cmd_s"] is None or f["stop_cmd_s"] > 2.0]
    # --- resources
    growth = rss_growth(res)
    fds = [r["open_files"] for r in res if r["life_s"] >= 600]
    ths = [r["threads"] for r in res if r["life_s"] >= 600]
    rec_dir = day.data / "record"
    files_now = sorted(rec_dir.glob("rec-*.mcap")) if rec_dir.is_dir() else []
    written = int(files_now[-1].name[4:10]) if files_now else 0      # numbered on: the files written
    frames_kept = 0
    for f in files_now:
        try:
            frames_kept += len(read_recording(f).frames)
        except BadInputError:
            pass
    size_now = sum(p.stat().st_size for p in rec_dir.glob("*") if p.is_file()) if rec_dir.is_dir() else 0
    rep = {
        "robot_hours": round(day.robot_s / 3600.0, 3), "wall_minutes": round(day.wall_s / 60.0, 1),
        "time_scale": day.k, "seed": day.args.seed, "lives": day.life,
        "unasked_exits": day.unasked_exits, "watchdog_restarts": day.watchdog_trips,
        "stop_timeouts": day.stop_timeouts, "watchdog_max_gap_wall_s": round(day.notify.max_gap, 3),
        "arrangements": {"handled": len(arrs), "distinct": len({a["arrangement"] for a in arrs}),
                         "decided": len(decided), "correct": n_ok,
                         "correct_pct": round(100.0 * n_ok / len(decided), 1) if decided else None,
                         "reference_pct": round(100.0 * sum(ref_ok) / len(ref_ok), 1) if ref_ok else None,
                         "outcome_ok": sum(a["outcome_ok"] for a in arrs), "timed_out": sum(a["timed_out"] for a in arrs),
                         "confusion": {f"{t}->{d}": n for (t, d), n in sorted(by_truth.items(), key=str)}},
        "collisions": sum(a["collided"] for a in arrs),
        "faults": kinds, "faults_injected": len(faults), "faults_recovered": sum(f["recovered"] for f in faults),
        "blind_or_deaf_stops_late": len(late),
        "blind_or_deaf_stop_max_s": max((f["stop_cmd_s"] for f in blind if f["stop_cmd_s"] is not None), default=None),
        "sigterm_states": dict(day.sigterm_states), "cycles_per_state": dict(day.transitions),
        "rss_growth": growth, "open_files_range": [min(fds), max(fds)] if fds else None,
        "threads_range": [min(ths), max(ths)] if ths else None,
        "recordings": {"files_written": written, "files_kept": len(files_now), "frames_kept": frames_kept,
                       "folder_mb_end": round(size_now / 1048576, 2),
                       "folder_mb_max": round(day.max_record_bytes / 1048576, 2),
                       "cap_mb": day.args.record_max_mb, "stops": len(day.recording_stops),
                       **day.kill_checks},
    }
    (out / "report.json").write_text(json.dumps(rep, indent=1))
    plot_resources(res, out / "resources.png")
    rep["table"] = table(rep)
    (out / "report.txt").write_text(rep["table"] + "\n")
    return rep


def table(rep: dict) -> str:
    a, r = rep["arrangements"], rep["recordings"]
    growth = rep["rss_growth"]
    worst = max((g["mb_per_h"] for g in growth), default=None)
    rows = [
        ("robot time / wall time", f"{rep['robot_hours']:.2f} h / {rep['wall_minutes']:.1f} min "
                                   f"(time scale {rep['time_scale']:g}, {rep['lives']} process lives)"),
        ("process exits / watchdog restarts not asked for",
         f"{len(rep['unasked_exits'])} / {rep['watchdog_restarts']} (stop timeouts {rep['stop_timeouts']})"),
        ("collisions", str(rep["collisions"])),
        ("arrangements handled", f"{a['handled']} ({a['distinct']} distinct; {a['timed_out']} timed out)"),
        ("entrance decisions vs ground truth",
         f"{a['correct']} of {a['decided']} = {a['correct_pct']} %"
         + (f" (per-arrangement figure of the same sets: {a['reference_pct']} %)" if a["reference_pct"] is not None else "")),
        ("outcome vs ground truth (through a corridor, not through a dead end)", f"{a['outcome_ok']} of {a['handled']}"),
        ("confusion (truth->decision)", ", ".join(f"{k} {v}" for k, v in a["confusion"].items())),
        ("faults injected / recovered", f"{rep['faults_injected']} / {rep['faults_recovered']}"),
        ("motors stopped after a blinding/deafening fault",
         f"max {rep['blind_or_deaf_stop_max_s']} s robot time; later than 2 s: {rep['blind_or_deaf_stops_late']}"),
        ("RSS growth after 10 min, per life >= 30 min",
         "; ".join(f"life {g['life']}: {g['mb_per_h']:+.2f} MB/h over {g['span_h']} h "
                   f"({g['rss_first_mb']}->{g['rss_last_mb']} MB)" for g in growth) or "no life long enough"),
        ("open files / threads (after 10 min)", f"{rep['open_files_range']} / {rep['threads_range']}"),
        ("recordings", f"{r['files_written']} files written, {r['files_kept']} kept ({r['frames_kept']} frames); folder {r['folder_mb_end']} MB at the end, "
                       f"max {r['folder_mb_max']} MB (cap {r['cap_mb']:g} MB); recording stopped {r['stops']} time(s)"),
        ("after each exit (kills included)",
         f"{r['checked']} checks; {r['mid_write']} kills mid-write; files cut short detected {r['detected_incomplete']}; "
         f"read back as good but bad {r['bad_as_good']}; corrupt inside {r['corrupt_inside']}"),
    ]
    lines = ["| measure | result |", "| --- | --- |"] + [f"| {k} | {v} |" for k, v in rows]
    lines += ["", "| fault | injected | recovered | recover median / max (s) | while moving | "
                  "stop commanded max (s) | standstill max (s) |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for k, f in rep["faults"].items():
        lines.append(f"| {k}{' *' if f['blind_or_deaf'] else ''} | {f['injected']} | {f['recovered']} | "
                     f"{f['recover_median_s']} / {f['recover_max_s']} | {f['while_moving']} | {f['stop_max_s']} | "
                     f"{f['standstill_max_s']} |")
    lines += ["", "\\* blinds or deafens the robot: its motors must be stopped within 2 s (robot time).", "",
              "SIGTERM by state: " + ", ".join(f"{s} {rep['sigterm_states'].get(s, 0)}" for s in SIGTERM_STATES),
              "cycles per state (transitions into it): "
              + ", ".join(f"{s} {n}" for s, n in sorted(rep["cycles_per_state"].items()))]
    if worst is not None:
        lines.append(f"worst RSS slope: {worst:+.2f} MB per robot hour")
    return "\n".join(lines)


def plot_resources(rows: list[dict], path: Path) -> None:
    from tools.plot import PALETTE, Figure, hstack, save_png

    if not rows:
        return
    t = np.array([r["robot_s"] for r in rows]) / 3600.0
    figs = []
    for key, label in (("rss_mb", "RSS [MB]"), ("open_files", "open files"), ("threads", "threads"),
                       ("record_mb", "record folder [MB]")):
        y = np.array([r[key] for r in rows], float)
        fig = Figure(title=label + " of the supervisor", xlabel="robot time [h]", ylabel=label, width=480, height=360)
        fig.scatter(t, y, color=PALETTE[len(figs) % len(PALETTE)], size=1)
        figs.append(fig.render())
    save_png(path, np.vstack([hstack(figs[:2]), hstack(figs[2:])]))
