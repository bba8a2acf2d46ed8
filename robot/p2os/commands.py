"""P2OS command numbers (client -> robot) and robot packet types, as tables (protocol sect. 7, 10, 11)."""
from __future__ import annotations

from enum import IntEnum


class Cmd(IntEnum):
    """Client command numbers; the comment gives the argument and its unit."""

    PULSE = 0        # none; keep-alive (SYNC0 before OPEN)
    OPEN = 1         # none or int 1; start servers and SIPs (SYNC1)
    CLOSE = 2        # none or int 1; end the session (SYNC2)
    ENABLE = 4       # int: 1 enable motors, 0 disable
    SETA = 5         # int: + accel, - decel, mm/s^2
    SETV = 6         # int: max translational speed, mm/s
    SETO = 7         # none: odometry to 0, 0, 0
    MOVE = 8         # int: translate +- mm
    ROTATE = 9       # alias of RVEL on ARIA/AMRISim; not used
    SETRV = 10       # int: max rotational speed, deg/s
    VEL = 11         # int: translational velocity, mm/s
    HEAD = 12        # int: absolute heading, deg (odometry frame)
    DHEAD = 13       # int: relative heading change, deg, + = CCW
    CONFIG = 18      # int: request one CONFIG packet (0x20)
    ENCODER = 19     # int: encoder packets
    RVEL = 21        # int: rotational velocity, deg/s, + = CCW
    SETRA = 23       # int: + rot accel, - rot decel, deg/s^2
    SONAR = 28       # int: 1 enable, 0 disable
    STOP = 29        # none: stop with normal deceleration
    VEL2 = 32        # int: (left << 8 | right) wheel speeds x Vel2Divisor
    IOREQUEST = 40   # int
    BUMPSTALL = 44   # int
    HOSTBAUD = 50    # int: baud index
    E_STOP = 55      # none: stop at maximum deceleration
    E_STALL = 56     # int
    BATTERYINFO = 62  # int
    BATTEST = 250    # int: fake battery decivolts
    RESET = 253      # none


class PacketType(IntEnum):
    """Robot -> client packet types a driver must know (everything else is ignored by length)."""

    SYNC0 = 0x00
    SYNC1 = 0x01
    SYNC2 = 0x02
    CONFIG = 0x20
    SIP_STOPPED = 0x32
    SIP_MOVING = 0x33
    ENCODER = 0x90
    IO = 0xF0
    RESET_NOTICE_A = 0xFE
    RESET_NOTICE_B = 0xFF


SIP_TYPES = (PacketType.SIP_STOPPED, PacketType.SIP_MOVING)
BAUD_INDEX = {9600: 0, 19200: 1, 38400: 2, 57600: 3, 115200: 4}
