"""The ``simulate`` settings of the corridor criterion and the limits: one table of data.

Each setting is one :class:`Setting` in :data:`SETTINGS`: its key (``simulate.<key>`` in
config.yaml), type, default (ours: the value config.yaml holds), range, one-line doc and the
field it sets in :class:`pta.simulate.CorridorCriterion` or :class:`pta.simulate.Limits`.
Everything else is derived from the table:

* the fields and defaults of CorridorCriterion and Limits (:func:`table_fields`);
* the config's ``simulate`` fields, their range checks and docs (robot/config.py);
* the mapping of a config's values to the two (:func:`split_values`; robot/simulation.py);
* the packed array the compiled twin receives (:func:`pack`, :data:`SLOTS`; pta/simulate_fast.py);
* the experiment's ``--criterion`` keys (:data:`KEYS`; tools/experiment).

The paper's values are a profile, data/config-paper.yaml, not defaults here.  Adding a setting
is one row below, plus the rule that uses it in the reference (pta/simulate.py) and its
compiled twin (pta/simulate_fast.py, which reads it from the packed array by its slot).
"""
from __future__ import annotations

import dataclasses
import enum
import math
import zlib
from dataclasses import dataclass
from typing import Any, Iterable, Mapping

import numpy as np

__all__ = ["CRITERION", "LIMITS", "Setting", "SETTINGS", "KEYS", "SLOTS", "LAYOUT_CODE", "by_key", "table_fields",
           "split_values", "fields_of", "pack", "slots_of", "layout_code"]

CRITERION, LIMITS = "criterion", "limits"


@dataclass(frozen=True)
class Setting:
    """One ``simulate`` setting.

    key : its name in config.yaml's ``simulate`` section.
    type : int, float, bool, str (with ``choices``), ``float | None`` (None: off or from elsewhere)
        or a tuple type (not packed: the compiled twin gets it as arrays of its own).
    default : ours, the value config.yaml holds.
    doc : the one-line comment of config.yaml.
    to : CRITERION or LIMITS, the object it sets.
    lo, hi, choices : the range the config checks (inclusive).
    field : the field it sets, when not named ``key``; part : its index when that field is a
        tuple made of several settings (``partial_rotations`` = (min, max)).
    unset : for a key whose null the config resolves elsewhere (the dead reckoning from the FM
        file), the value the pta object takes without a config.
    """

    key: str
    type: Any
    default: Any
    doc: str
    to: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple[str, ...] | None = None
    field: str | None = None
    part: int | None = None
    unset: float | None = None

    @property
    def name(self) -> str:
        """The field of CorridorCriterion or Limits it sets."""
        return self.field or self.key

    @property
    def packed(self) -> bool:
        """A scalar, so a slot of :func:`pack` (the tuple-valued settings are not)."""
        return self.type in (int, float, bool, float | None) or (self.type is str and self.choices is not None)

    @property
    def pta_default(self) -> Any:
        """Its value in CorridorCriterion or Limits without a config."""
        return self.unset if self.default is None and self.unset is not None else self.default


SETTINGS: tuple[Setting, ...] = (
    # ------------------------------------------------------------------ limits (pta.simulate.Limits)
    Setting("max_trials", int, 13, "simulation trials per run (paper Sect. 3.4: 30; 13: the first trial, up to 4 aimed "
            "restarts and the schedule's 8, after which drawn restarts found a passage in 0.2-0.5 % of corridors; "
            "docs/method.md)", LIMITS, lo=1, hi=10000),
    Setting("max_steps", int, 90, "moves a trial may take (paper Sect. 3.4: 60, the paper's criterion: surviving "
            "them is a corridor; with the through criterion the room to get past a deep arrangement)", LIMITS,
            lo=1, hi=10000),
    Setting("max_im_invocations", int, 300, "IM invocations after which a trial stops (paper Sect. 4.1.2: 300)",
            LIMITS, lo=1, hi=1000000),
    Setting("collision_veto", bool, True, "a forward move the FMs predict to collide is replaced by a turn (the last "
            "turn's direction, else the one the IM prefers) instead of ending the trial (false: the paper); "
            "pta/simulate.py, docs/method.md 'Collision veto'", LIMITS),
    Setting("partial_from", str, "first", "PARTIAL restart: branch from the run's first trial, whose prefix is the "
            "way in (previous: from the previous trial, the paper Sect. 4.1.3)", LIMITS,
            choices=("first", "previous")),
    Setting("partial_turns", str, "alternate", "PARTIAL restart: direction of the rotations, drawn at the first "
            "restart and the other way at each later one (random: drawn at every restart, the paper)", LIMITS,
            choices=("alternate", "random")),
    Setting("partial_rotations_min", int, 3, "PARTIAL restart: fewest rotations, drawn uniformly up to "
            "partial_rotations_max (paper Sect. 4.1.3: 3 and 3)", LIMITS, lo=1, hi=1000,
            field="partial_rotations", part=0),
    Setting("partial_rotations_max", int, 7, "PARTIAL restart: most rotations (7 x 13.7 deg = 96 deg, about the "
            "right angle a side exit beside the entrance needs)", LIMITS, lo=1, hi=1000,
            field="partial_rotations", part=1),
    Setting("partial_schedule", tuple[tuple[float, int], ...], ((0.4, 6), (0.9, 6), (0.1, 6), (0.65, 6)),
            "PARTIAL restart: [branch fraction 0-1 of the branch range, rotations] fixing the first restarts pair "
            "by pair (one to each side under alternate; 6 x 13.7 deg = 82 deg); the restarts after it draw ([]: "
            "every restart draws, the paper)", LIMITS),
    Setting("partial_aim", int, 4, "PARTIAL restart: the first restarts, at most this many, one per opening, widest "
            "first, aim at the openings the perceived state shows (a gap of partial_aim_gap_m or more in the ring of "
            "obstacles, not the mouth): branch where the first trial's pose sees the opening nearest, turn toward it; "
            "partial_schedule and the drawn restarts follow (0: off; only with partial_from: first); "
            "pta.simulate.aim_restarts", LIMITS, lo=0, hi=1000),
    Setting("partial_aim_gap_m", float, 0.7, "PARTIAL restart: the least gap between obstacle surfaces, m, that "
            "partial_aim takes for an opening (0.70: the ground truth's passage disc)", LIMITS, lo=0.0, hi=100.0),
    # ------------------------------------------------------------------ criterion (pta.simulate.CorridorCriterion)
    Setting("max_turns", int, 20, "corridor criterion: at most this many turns in a trial (paper Sect. 3.4: 20)",
            CRITERION, lo=0, hi=10000),
    Setting("max_turn_imbalance", int, 10, "corridor criterion: |left - right turns| at most this (paper Sect. "
            "3.4: 10)", CRITERION, lo=0, hi=10000),
    Setting("max_w_px", float | None, None, "extra criterion, clearance: largest predicted w along the path, px "
            "(null: off)", CRITERION, lo=1.0, hi=2000.0),
    Setting("max_retreat_m", float | None, 0.1, "extra criterion: after a forward move, the dead-reckoned position "
            "along the initial heading at least -this, m (a way through does not go back out past the entrance, "
            "turned about or sideways; null: off)", CRITERION, lo=0.0, hi=100.0),
    Setting("min_progress_m", float | None, 0.3, "extra criterion: dead-reckoned progress along the initial heading "
            "of a complete trial, m, at least this (null: off)", CRITERION, lo=-100.0, hi=100.0),
    Setting("progress_from", str, "mouth", "extra criteria: progress (min_progress_m) is measured from the start "
            "along the initial heading (start), or from the perceived mouth, the line through the two obstacles "
            "either side of the widest gap in bearing, along its normal (mouth; retreat then along that normal too, from the line when the start is inside it); pta.simulate.perceived_mouth",
            CRITERION, choices=("start", "mouth")),
    Setting("approach_mouth_m", float | None, 0.6, "a start more than this before the perceived mouth line, m, "
            "first imagines driving to the mouth's midpoint and facing along its axis, as the supervisor drives "
            "there before it decides (each move predicted by the FM and counted); the trials start there (null: "
            "off, the paper: trials start where the robot stands); pta.simulate.approach_of", CRITERION,
            lo=0.0, hi=100.0),
    Setting("max_net_rotation_deg", float | None, None, "extra criterion: |net rotation| of a complete trial, deg, "
            "at most this (null: off)", CRITERION, lo=0.0, hi=100000.0),
    Setting("clear_ahead_deg", float | None, 75.0, "through criterion: a trial meets the corridor criterion once "
            "every predicted obstacle is more than this many deg from straight ahead (and the end criteria hold); "
            "one that only survives max_steps does not (null: off, the paper's rule)", CRITERION, lo=0.0, hi=179.9),
    Setting("trials_to_agree", int, 1, "a run is a corridor when this many trials met the criterion (paper: 1)",
            CRITERION, lo=1, hi=10000),
    Setting("step_m", float | None, None, "dead reckoning: executed forward step, m (null: the FM file's "
            "forward.step_m)", CRITERION, lo=0.001, hi=10.0, unset=0.0767),    # models/fm.yaml's step
    Setting("turn_deg", float | None, None, "dead reckoning: executed rotation, deg (null: from the FM file's left "
            "rotation dx / K, K = pan_w / 2 pi)", CRITERION, lo=0.01, hi=180.0, unset=13.7),  # paper Sect. 3.2.1
)


def by_key(table: Iterable[Setting] = SETTINGS) -> dict[str, Setting]:
    """key -> Setting; ValueError on a repeated key or an unknown target."""
    out: dict[str, Setting] = {}
    for s in table:
        if s.key in out:
            raise ValueError(f"simulate setting {s.key!r} declared twice")
        if s.to not in (CRITERION, LIMITS):
            raise ValueError(f"simulate setting {s.key!r}: to must be {CRITERION!r} or {LIMITS!r}, got {s.to!r}")
        out[s.key] = s
    return out


KEYS: tuple[str, ...] = tuple(by_key())            # the experiment's --criterion keys, table order


def table_fields(to: str, table: Iterable[Setting] = SETTINGS):
    """Class decorator, below ``@dataclass``: the table's settings for ``to`` as annotated fields
    with their defaults (ours), in table order after the class's own fields; settings with a
    ``part`` make one tuple field."""
    def add(cls):
        notes = dict(cls.__dict__.get("__annotations__", {}))
        parts: dict[str, list[Setting]] = {}
        for s in table:
            if s.to != to:
                continue
            if s.part is None:
                notes[s.name] = s.type
                setattr(cls, s.name, s.pta_default)
            else:
                parts.setdefault(s.name, []).append(s)
        for name, group in parts.items():
            group = sorted(group, key=lambda s: s.part)
            if [s.part for s in group] != list(range(len(group))):
                raise ValueError(f"{name}: parts {[s.part for s in group]} are not 0, 1, ...")
            notes[name] = tuple[tuple(s.type for s in group)]
            setattr(cls, name, tuple(s.pta_default for s in group))
        cls.__annotations__ = notes
        return cls
    return add


def split_values(values: Mapping[str, Any], table: Iterable[Setting] = SETTINGS) -> tuple[dict, dict]:
    """A ``simulate`` section's values (key -> value; keys not in the table are ignored) ->
    (CorridorCriterion kwargs, Limits kwargs), the parts gathered into their tuple fields."""
    out: dict[str, dict] = {CRITERION: {}, LIMITS: {}}
    parts: dict[tuple[str, str], dict[int, Any]] = {}
    for s in table:
        if s.key not in values:
            continue
        if s.part is None:
            out[s.to][s.name] = values[s.key]
        else:
            parts.setdefault((s.to, s.name), {})[s.part] = values[s.key]
    for (to, name), got in parts.items():
        want = sorted(s.part for s in table if s.to == to and s.name == name)
        if sorted(got) != want:
            missing = [s.key for s in table if s.name == name and s.part not in got]
            raise ValueError(f"{name}: needs {', '.join(missing)} too")
        out[to][name] = tuple(got[i] for i in want)
    return out[CRITERION], out[LIMITS]


def slots_of(table: Iterable[Setting] = SETTINGS) -> dict[str, int]:
    """key -> its index in :func:`pack`'s array (the scalar settings, table order)."""
    return {s.key: i for i, s in enumerate(s for s in table if s.packed)}


SLOTS: dict[str, int] = slots_of()


def layout_code(table: Iterable[Setting] = SETTINGS) -> float:
    """A number naming the packed layout (CRC-32 of the packed keys in order), exact in a float."""
    return float(zlib.crc32(",".join(slots_of(table)).encode()))


LAYOUT_CODE: float = layout_code()


def _slot_value(s: Setting, value: Any) -> float:
    if isinstance(value, enum.Enum):
        value = value.value
    if s.choices is not None:
        return float(s.choices.index(value))               # a choice: its index in ``choices``
    if value is None:
        return math.nan                                     # off
    return float(value)                                     # bool: 1.0 / 0.0


def pack(criterion, limits, table: Iterable[Setting] = SETTINGS) -> np.ndarray:
    """The scalar settings of ``criterion`` and ``limits`` as one float array, in :func:`slots_of`
    order: numbers as floats, None (off) NaN, bools 1.0 / 0.0, a choice its index in ``choices``."""
    objs = {CRITERION: criterion, LIMITS: limits}
    out = [math.nan] * len(slots_of(table))
    for s, i in zip((s for s in table if s.packed), range(len(out))):
        v = getattr(objs[s.to], s.name)
        out[i] = _slot_value(s, v if s.part is None else v[s.part])
    return np.array(out, np.float64)


def fields_of(obj) -> dict:
    """The fields of a frozen dataclass as a dict (a config section, for :func:`split_values`)."""
    return {f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}
