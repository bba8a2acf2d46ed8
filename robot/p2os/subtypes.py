"""The robot subtypes we know, as one table: conversion factors and limits (docs/p2os.md sect. 9).

The SYNC2 reply's subtype picks the row; the driver converts SIPs with it and the simulated
robot reports in its units, so both read the same numbers.  To support another subtype, add
its row from ARIA's ``params/<subtype>.p``.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Subtype:
    """One robot subtype's parameters (ARIA's params file; units in the names)."""

    dist_mm: float             # DistConvFactor: robot distance unit -> mm
    angle_rad: float           # AngleConvFactor: angle unit -> rad
    vel_mm_s: float            # VelConvFactor: velocity unit -> mm/s
    diff_conv: float           # DiffConvFactor, 1/mm: rot vel (rad/s) = (R - L) / 2 * diff_conv
    vel2_divisor: float        # Vel2Divisor: mm/s per VEL2 wheel step
    trans_vel_top: int         # MaxVelocity, mm/s (reported as TransVelTop in CONFIG)
    rot_vel_top: int           # MaxRVelocity, deg/s (RotVelTop)
    trans_accel_top: int       # mm/s^2 and deg/s^2: ARIA's params give none; these are what
    rot_accel_top: int         # our simulated robot reports as TransAccelTop / RotAccelTop


SUBTYPES: dict[str, Subtype] = {
    "p3dx-sh": Subtype(dist_mm=1.0, angle_rad=0.001534, vel_mm_s=1.0, diff_conv=0.0056, vel2_divisor=20.0,
                       trans_vel_top=2200, rot_vel_top=500, trans_accel_top=5000, rot_accel_top=2000),
    "p3dx": Subtype(dist_mm=0.485, angle_rad=0.001534, vel_mm_s=1.0, diff_conv=0.0056, vel2_divisor=20.0,
                    trans_vel_top=2200, rot_vel_top=500, trans_accel_top=5000, rot_accel_top=2000),
}


def subtype_params(subtype: str) -> Subtype:
    """The row of a SYNC2 subtype (case-insensitive, as ARIA lower-cases it); KeyError names the known ones."""
    try:
        return SUBTYPES[subtype.lower()]
    except KeyError as err:
        raise KeyError(f"unknown robot subtype {subtype!r} (known: {', '.join(SUBTYPES)})") from err
