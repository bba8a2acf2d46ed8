"""`python -m tools.soak` (make soak): a simulated lab day for the service; see tools/soak/day.py.

    python -m tools.soak [--hours 8] [--time-scale 8] [--out runs/soak] [--seed 2501]
                         [--arrangements N] [--faults-each N] [--fault-gap-s 120] [--record-max-mb 20]

Prints the report's table and writes it (report.txt, report.json, CSV files, resources.png) under --out.
Exit 0 when the day met its goals (no exit or watchdog restart not asked for, no collision, every
fault recovered, every blinding or deafening fault's motors stopped within 2 s, the recordings
within their cap and never a bad one read back as good), else 1.
"""
from __future__ import annotations

import argparse
import json
import sys
import time


def goals_met(rep: dict) -> list[str]:
    """What the day missed (empty: every goal met)."""
    miss = []
    if rep["unasked_exits"] or rep["watchdog_restarts"]:
        miss.append(f"{len(rep['unasked_exits'])} exits and {rep['watchdog_restarts']} watchdog restarts not asked for")
    if rep["collisions"]:
        miss.append(f"{rep['collisions']} collisions")
    if rep["faults_recovered"] != rep["faults_injected"]:
        miss.append(f"{rep['faults_injected'] - rep['faults_recovered']} faults not recovered")
    if rep["blind_or_deaf_stops_late"]:
        miss.append(f"{rep['blind_or_deaf_stops_late']} motor stops later than 2 s")
    r = rep["recordings"]
    if r["folder_mb_max"] > r["cap_mb"]:
        miss.append(f"recordings {r['folder_mb_max']} MB above the cap {r['cap_mb']} MB")
    if r["bad_as_good"] or r["corrupt_inside"]:
        miss.append(f"{r['bad_as_good']} bad records read back as good, {r['corrupt_inside']} corrupt inside")
    return miss


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tools.soak", description=__doc__.split("\n")[0])
    ap.add_argument("--hours", type=float, default=8.0, help="robot hours of the day (default 8)")
    ap.add_argument("--time-scale", type=float, default=8.0, help="robot seconds per wall second (default 8)")
    ap.add_argument("--out", default="runs/soak", help="output folder (default runs/soak)")
    ap.add_argument("--config", default=None, help="config the child runs with (its overrides on top)")
    ap.add_argument("--seed", type=int, default=2501, help="seed of the world, the faults and their times")
    ap.add_argument("--arrangement-seed", type=int, default=7001,
                    help="first tools.gen_arrangements seed of the sets (seeds used nowhere else)")
    ap.add_argument("--sets", type=int, default=5, help="arrangement sets (60 each; default 5)")
    ap.add_argument("--arrangements", type=int, default=0,
                    help="stop after this many arrangements once the faults are done (0: run --hours)")
    ap.add_argument("--faults-each", type=int, default=0, help="inject this many of each kind, then no more (0: no limit)")
    ap.add_argument("--fault-gap-s", type=float, default=120.0, help="mean robot seconds between faults")
    ap.add_argument("--record-max-mb", type=float, default=20.0, help="supervisor.record_max_mb of the child")
    ap.add_argument("--sample-s", type=float, default=20.0, help="robot seconds between resource samples")
    ap.add_argument("--quiet-from-h", type=float, default=2.0,
                    help="no restarts (signals) and no full disk from this robot hour ... (one long process life)")
    ap.add_argument("--quiet-to-h", type=float, default=6.0, help="... to this one")
    ap.add_argument("--no-reference", dest="reference", action="store_false",
                    help="skip the per-arrangement reference decisions")
    args = ap.parse_args(argv)
    if not 0.5 <= args.time_scale <= 40:
        print(f"--time-scale {args.time_scale}: expected 0.5..40", file=sys.stderr)
        return 2
    from tools.soak.day import Day

    t0 = time.monotonic()
    day = Day(args)
    rep = day.run()
    print(rep["table"])
    print(f"\nreport: {day.out / 'report.txt'}, {day.out / 'report.json'}; plot: {day.out / 'resources.png'}; "
          f"CSV: resources.csv, faults.csv, arrangements.csv; wall time {time.monotonic() - t0:.0f} s")
    miss = goals_met(rep)
    print("goals: " + ("all met" if not miss else "MISSED: " + "; ".join(miss)))
    print(json.dumps({k: rep[k] for k in ("robot_hours", "wall_minutes", "faults_injected", "faults_recovered",
                                          "collisions")}))
    return 0 if not miss else 1


if __name__ == "__main__":
    sys.exit(main())
