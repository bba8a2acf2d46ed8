"""Compiled twin of :mod:`pta.simulate` (numba): the same runs, draw for draw, much faster.

:func:`simulate_run_fast` takes the same arguments as :func:`pta.simulate.simulate_run` and
returns the same :class:`~pta.simulate.RunResult` (sequences, labels, counts, trial ends); the
tests hold it to the reference on random states in all 24 conditions.  The whole run (IM,
visual and tactile FM, anti-oscillation, collision veto, restart, criteria) is one compiled call; under
PARTIAL the new trial's prefix states are the previous trial's, left in place in one state
buffer (nothing recomputed, nothing copied), or, when it branches from the first trial, copied
back from a second buffer that keeps the first trial's sequence and states.  Draws come from the run's own
``numpy.random.Generator``, which numba advances in place (``rng.random()``, as the reference).

The compiled code is written with the reference's names: moves and trial ends are module-level
ints taken from :class:`~pta.moves.Move` and :class:`~pta.simulate.TrialEnd`; the run's inputs
come as four named tuples (:class:`FmArrays`, :class:`ImArrays`, :class:`RunSettings`,
:class:`TrialsOut`); the criterion and the limits as one float array packed by the settings
table (:func:`pta.simulate_settings.pack`), read by slot.

The IM is evaluated inside the compiled code when it is a *circle-span IM*: each module is
linear in a binary blob image (paper Eq. 4), and the blob image is a union of circles, so
q_k = const_k + sum over the covered pixels of beta_k, summed row by row as differences of
per-row prefix sums of beta over the union of the circles' spans (a pixel covered twice
counts once).  :class:`CircleSpanIM` holds those arrays and gives the numpy ``qhat`` of the
same image (drawn, then the dot product), so it also serves the reference.  An IM that
:func:`span_arrays_of` does not know falls back to the reference (correct, not fast), with one
warning line on the ``pta.simulate_fast`` logger.

Rasterisation of :class:`CircleSpanIM` follows ``pta.blob`` (the blob-image module of the IM):
an obstacle (w, x, y) is a circle of centre column u = mod((x + pan_w / 2) sx, blob_w), centre
row v = (y + h-hat(w) / 2) sy with h-hat(w) = max(a + b w + c w^2, 0), and radius
r = radius_scale sx max(w, 0) / 2 (sx = blob_w / pan_w, sy = blob_h / pan_h); pixel (i, j) is
white when (j + 0.5 - u')^2 + (i + 0.5 - v)^2 <= r^2 for u' one of u - blob_w, u, u + blob_w
(the panorama is closed).  The mapping is passed as the 8 numbers of
``pta.blob.BlobMapping.to_array``, so the trained IM (means, betas, blob mapping) gives
``span_arrays()`` = (row prefix sums of beta, 0.5 - beta . x-bar, mapping.to_array()).

Compiled code is cached (``cache=True``); numba writes the cache beside this file unless
``NUMBA_CACHE_DIR`` names another directory (set it where the source tree is read-only).
The first call in a fresh process without a cache compiles (seconds; see tools/bench/bench_simulate.py).
"""
from __future__ import annotations

import inspect
import logging
import math
import zlib
import dataclasses
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

import pta.simulate as _reference
from pta.forward import ForwardModel, GeometricFM, PaperFM
from pta.moves import Move, format_moves
from pta.simulate import (START, AntiOscillation, Condition, CorridorCriterion, IMType, Limits, Mouth, PartialFrom,
                          PartialTurns, Restart, RunResult, TrialEnd, TrialResult, aim_geometry, aim_restarts, approach_of, crossed_mouth, mouth_of, with_approach,
                          run_label, simulate_run)
from pta.simulate_settings import LAYOUT_CODE, SLOTS, by_key, pack

__all__ = ["CircleSpanIM", "span_arrays_of", "simulate_run_fast", "simulate_runs", "spawn_generators"]

_log = logging.getLogger(__name__)

# --------------------------------------------------------------------------- codes of the compiled code
# Module-level ints, which numba compiles in as constants, taken from the reference's enums.
_F, _L, _R = int(Move.FORWARD), int(Move.LEFT), int(Move.RIGHT)
_MET, _COLLISION, _TURNS, _IMBALANCE, _CLEARANCE = (int(TrialEnd.MET), int(TrialEnd.COLLISION), int(TrialEnd.TURNS),
                                                    int(TrialEnd.IMBALANCE), int(TrialEnd.CLEARANCE))
_IM_CAP, _PROGRESS, _NET_ROTATION, _NOT_CLEAR, _RETREAT = (int(TrialEnd.IM_CAP), int(TrialEnd.PROGRESS),
                                                           int(TrialEnd.NET_ROTATION), int(TrialEnd.NOT_CLEAR),
                                                           int(TrialEnd.RETREAT))
_RUNNING = -1                                              # no TrialEnd yet: the trial goes on
assert _RUNNING not in {int(e) for e in TrialEnd}

_DET, _PROB, _RANDOM = 0, 1, 2                             # the IM
_IM_CODE = {IMType.DET: _DET, IMType.PROB: _PROB, IMType.RANDOM: _RANDOM}
_AO_NONE, _AO_CONTINUE, _AO_FORWARD, _AO_FORWARD_CONTINUE = 0, 1, 2, 3      # anti-oscillation
_AO_CODE = {AntiOscillation.NONE: _AO_NONE, AntiOscillation.CONTINUE: _AO_CONTINUE,
            AntiOscillation.FORWARD: _AO_FORWARD, AntiOscillation.FORWARD_CONTINUE: _AO_FORWARD_CONTINUE}

# The settings array ``cr`` the compiled run receives: the table's scalar settings
# (pta.simulate_settings.pack: the slot of key k is SLOTS[k]), then three slots of the fast path's own.
_S_MAX_TRIALS, _S_MAX_STEPS, _S_MAX_IM = SLOTS["max_trials"], SLOTS["max_steps"], SLOTS["max_im_invocations"]
_S_VETO, _S_FROM, _S_TURNS_RULE = SLOTS["collision_veto"], SLOTS["partial_from"], SLOTS["partial_turns"]
_S_ROT_LO, _S_ROT_HI = SLOTS["partial_rotations_min"], SLOTS["partial_rotations_max"]
_S_MAX_TURNS, _S_MAX_IMB, _S_MAX_W = SLOTS["max_turns"], SLOTS["max_turn_imbalance"], SLOTS["max_w_px"]
_S_MAX_BACK, _S_MIN_PROG, _S_MAX_ROT = SLOTS["max_retreat_m"], SLOTS["min_progress_m"], SLOTS["max_net_rotation_deg"]
_S_AGREE, _S_STEP, _S_TURN = SLOTS["trials_to_agree"], SLOTS["step_m"], SLOTS["turn_deg"]
_S_W_MAX, _S_CLEAR_PX, _S_LAYOUT = len(SLOTS), len(SLOTS) + 1, len(SLOTS) + 2   # Limits.w_max, clear_px, layout
_S_MOUTH_M, _S_AXIS_DEG = len(SLOTS) + 3, len(SLOTS) + 4   # the run's pta.simulate.Mouth (offset, axis)
_S_MOUTH_LINE = len(SLOTS) + 5                             # and its line, 4 slots (NaN: none)
_crossed_mouth = njit(cache=True)(crossed_mouth)           # the reference's source, compiled
_S_SOURCE = len(SLOTS) + 9                                 # the CRC of the two functions below' source
_S_AIM = SLOTS["partial_aim"]
_aim_restarts = njit(cache=True)(aim_restarts)             # the reference's source, compiled
_FIRST = float(by_key()["partial_from"].choices.index(PartialFrom.FIRST.value))     # a choice's slot value
_ALTERNATE = float(by_key()["partial_turns"].choices.index(PartialTurns.ALTERNATE.value))
# Compiled in, so that a cached compilation made for another table's layout refuses to run (numba's
# cache sees changes to this file, not to pta/simulate_settings.py).
_LAYOUT = LAYOUT_CODE
# Likewise for the reference's functions compiled into _run (aim_restarts, crossed_mouth): numba's cache of _run
# sees changes to this file, not to pta/simulate.py, so the source they were compiled from is checked too.
# The module constants aim_restarts reads are compiled in as well, so their values count too.
_SOURCE = float(zlib.crc32((inspect.getsource(aim_restarts) + inspect.getsource(crossed_mouth)
                            + repr([getattr(_reference, c) for c in sorted(vars(_reference)) if c.startswith("AIM_")])
                            ).encode()))


class FmArrays(NamedTuple):
    """The visual FM for the compiled code (:func:`_fm_arrays`)."""

    kind: int                 # 0: PaperFM, 1: GeometricFM
    coef: np.ndarray          # (8,) its coefficients
    rot: np.ndarray           # (2, 3) (dw, dx, dy) of L, R
    pan_w: float              # panorama width, px
    corr: np.ndarray          # (5,) correction step: (on, w_from_y a, b, y_from_w a, b)


class ImArrays(NamedTuple):
    """The IM for the compiled code: its kind and its circle-span arrays (:func:`span_arrays_of`)."""

    kind: int                 # _DET, _PROB, _RANDOM
    prefix: np.ndarray        # (3, H, W + 1) row prefix sums of beta
    const: np.ndarray         # (3,)
    circle: np.ndarray        # (8,) the blob mapping


class RunSettings(NamedTuple):
    """The condition's anti-oscillation and restart, the settings array, the PARTIAL schedule."""

    ao: int                   # _AO_NONE ... _AO_FORWARD_CONTINUE
    partial: bool             # Restart.PARTIAL
    cr: np.ndarray            # the settings array (slots _S_* above)
    sched_f: np.ndarray       # (n_stages,) Limits.partial_schedule's fractions
    sched_r: np.ndarray       # (n_stages,) and rotations
    aim_geom: np.ndarray      # (8,) pta.simulate.aim_geometry


class TrialsOut(NamedTuple):
    """Filled per trial by the compiled run."""

    moves: np.ndarray         # (max_trials, max_steps) uint8, the final sequence of each trial
    length: np.ndarray        # (max_trials,) its length
    end: np.ndarray           # (max_trials,) its TrialEnd
    fm: np.ndarray            # (max_trials,) FM invocations
    im: np.ndarray            # (max_trials,) IM invocations


# --------------------------------------------------------------------------- the circle-span IM
@dataclass(frozen=True, eq=False)
class CircleSpanIM:
    """A linear IM on a binary blob image of circles (paper Eq. 4), in compiled-friendly arrays.

    beta : (3, blob_h, blob_w) float, the modules' coefficients per pixel (white = 1), PAIRS order.
    const : (3,) float, q_k of a black image: 0.5 - beta_k . x-bar_k.
    mapping : (a, b, c, radius_scale, pan_w, pan_h, blob_w, blob_h), the layout of
        ``pta.blob.BlobMapping.to_array`` (see the module docstring for the circles).
    """

    beta: np.ndarray
    const: np.ndarray
    mapping: tuple[float, ...] = (-2.239, 0.6501, -0.001803, 1.0, 1571, 214, 197, 42)

    def __post_init__(self):
        mapping = np.asarray(self.mapping, np.float64).reshape(-1)
        if mapping.shape != (8,) or not np.all(np.isfinite(mapping)):
            raise ValueError(f"mapping: expected 8 finite numbers, got {self.mapping!r}")
        beta = np.ascontiguousarray(self.beta, np.float64)
        if beta.shape != (3, int(mapping[7]), int(mapping[6])):
            raise ValueError(f"beta: expected (3, {int(mapping[7])}, {int(mapping[6])}), got {beta.shape}")
        object.__setattr__(self, "beta", beta)
        object.__setattr__(self, "const", np.ascontiguousarray(self.const, np.float64).reshape(3))
        object.__setattr__(self, "mapping", tuple(float(v) for v in mapping))
        prefix = np.zeros(beta.shape[:2] + (beta.shape[2] + 1,))
        np.cumsum(beta, axis=2, out=prefix[:, :, 1:])    # prefix[k, i, j] = sum of beta[k, i, :j]
        object.__setattr__(self, "_prefix", prefix)

    def span_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(prefix (3, H, W + 1), const (3,), mapping (8,)) for the compiled evaluation."""
        return self._prefix, self.const, np.asarray(self.mapping, np.float64)

    def circles(self, s: np.ndarray):
        """Centre column u in [0, W), centre row v, radius r (blob px) of states s (..., n, 3)."""
        a, b, c, scale, pan_w, pan_h, bw, bh = self.mapping
        s = np.asarray(s, np.float64)
        w, x, y = s[..., 0], s[..., 1], s[..., 2]
        sx, sy = bw / pan_w, bh / pan_h
        h = np.maximum(a + w * (b + c * w), 0.0)         # h-hat(w), panorama px
        u = np.mod((x + pan_w / 2.0) * sx, bw)
        u = np.where(u >= bw, 0.0, u)
        v = (y + 0.5 * h) * sy
        r = 0.5 * scale * sx * np.maximum(w, 0.0)
        return u, v, r

    def image(self, s: np.ndarray) -> np.ndarray:
        """The blob images: s (n, n_obstacles, 3), NaN rows absent -> (n, H, W) bool (drawn)."""
        s = np.asarray(s, np.float64)
        s = np.where(np.isnan(s).any(axis=-1, keepdims=True), np.nan, s)
        u, v, r = self.circles(s)
        _, h, w_img = self.beta.shape
        jc = np.arange(w_img, dtype=np.float64) + 0.5
        ic = np.arange(h, dtype=np.float64) + 0.5
        dy = ic - v[..., None]                            # (n, m, H)
        dy2 = (dy * dy)[..., :, None]
        r2 = (r * r)[..., None, None]
        out = np.zeros(u.shape[:-1] + (h, w_img), bool)
        for k in (-1.0, 0.0, 1.0):                        # the centre and its copies across the seam
            dx = jc - (u + k * w_img)[..., None]          # (n, m, W)
            with np.errstate(invalid="ignore"):
                out |= ((dx * dx)[..., None, :] + dy2 <= r2).any(axis=-3)
        return out

    def qhat(self, s: np.ndarray) -> np.ndarray:
        """Module outputs q (n, 3) for states s (n, n_obstacles, 3): const + beta . image (paper Eq. 4)."""
        img = self.image(s).astype(np.float64)
        return self.const + np.einsum("nhw,khw->nk", img, self.beta)


# --------------------------------------------------------------------------- compiled parts
@njit(cache=True)
def _wrap_x(x, pan_w):
    half = pan_w / 2.0                                     # pta.geometry.wrap_x_one
    r = np.fmod(np.fmod(x + half, pan_w) + pan_w, pan_w) - half   # fmod is exact
    return r - pan_w if r >= half else r


@njit(cache=True)
def _y_rel(w, c0, c1, c2, wv, has_v):
    if has_v:                                              # GeometricFM.y_rel_one
        w = min(w, wv) if c2 < 0 else max(w, wv)
    return c0 + c1 * w + c2 * w * w


@njit(cache=True)
def _predict(src, dst, n, move, fm):
    """ForwardModel.predict_one for every obstacle: src (n, 3) -> dst (n, 3); fm an FmArrays."""
    coef, pan_w, corr = fm.coef, fm.pan_w, fm.corr
    for o in range(n):
        w, x, y = src[o, 0], src[o, 1], src[o, 2]
        if move == _F:
            if fm.kind == 0:                                  # PaperFM, paper Sect. 3.2.1 Eqs. 2-3
                g = 2.0 * math.pi * x / pan_w
                c, sn = math.cos(g), math.sin(g)
                dw = c * (coef[0] * y * y + coef[1] * y)
                dx = sn * (coef[2] * y * y + coef[3] * y)
                dy = c * (coef[4] * y * y + coef[5] * y)
            else:                                          # GeometricFM.forward_delta_one
                radius, step, w0 = coef[0], coef[1], coef[2]
                k = pan_w / (2.0 * math.pi)
                u = min(max((w - w0) / (2.0 * k), 1e-6), math.pi / 2)
                d = radius / math.sin(u)
                alpha = -x / k
                px = d * math.cos(alpha) - step
                py = d * math.sin(alpha)
                d2 = math.hypot(px, py)
                w2 = w0 + 2.0 * k * (math.pi / 2 if d2 <= radius else math.asin(radius / d2))
                x2 = -k * math.atan2(py, px)
                has_v = coef[7] != 0.0
                dw = w2 - w
                dx = _wrap_x(x2 - x, pan_w)
                dy = (_y_rel(w2, coef[3], coef[4], coef[5], coef[6], has_v)
                      - _y_rel(w, coef[3], coef[4], coef[5], coef[6], has_v))
        else:
            r = 0 if move == _L else 1                     # rot rows: L, R
            dw, dx, dy = fm.rot[r, 0], fm.rot[r, 1], fm.rot[r, 2]
        w, x, y = w + dw, _wrap_x(x + dx, pan_w), y + dy
        if corr[0] != 0.0:                                 # correction step, paper Sect. 3.2.2
            w_corr = (w + (corr[1] * y + corr[2])) / 2.0
            w, y = w_corr, corr[3] * w_corr + corr[4]
        dst[o, 0], dst[o, 1], dst[o, 2] = w, x, y


@njit(cache=True)
def _collides(s, n, w_max):
    for o in range(n):
        if s[o, 0] > w_max:
            return True
    return False


@njit(cache=True)
def _inside(j, c, dy2, r2):
    dx = (j + 0.5) - c
    return dx * dx + dy2 <= r2


@njit(cache=True)
def _qhat_spans(s, n, prefix, const, mapping, q, ps, pe, cnt):
    """q (3,) of state s (n, 3): paper Eq. 4 over the union of the circles' runs per row,
    from row prefix sums of beta.  Pixels as CircleSpanIM.image, bit for bit: the runs start
    from the sqrt guess and are settled by the same pixel-centre test.

    Written for speed (this is most of a run's time) with the same arithmetic: the seam copies a
    circle needs are found once per circle, the guesses are rounded as floats (np.ceil, np.floor:
    no int round trip on the path to the tests), and q is summed in locals, in the same order
    (row by row, runs by start), then stored."""
    a, b, c, scale, pan_w, pan_h, bw, bh = (mapping[0], mapping[1], mapping[2], mapping[3],
                                            mapping[4], mapping[5], mapping[6], mapping[7])
    h = prefix.shape[1]
    w_img = prefix.shape[2] - 1
    last = w_img - 1.0
    sx, sy = bw / pan_w, bh / pan_h
    cnt[:] = 0
    for o in range(n):
        w, x, y = s[o, 0], s[o, 1], s[o, 2]
        hh = max(a + w * (b + c * w), 0.0)
        u = np.fmod((x + pan_w / 2.0) * sx, bw)          # numpy's mod: sign of the divisor
        if u < 0:
            u += bw
        if u >= bw:
            u = 0.0
        if not u == u:                                     # a NaN column: no pixels
            continue
        v = (y + 0.5 * hh) * sy
        r = 0.5 * scale * sx * max(w, 0.0)
        r2 = r * r
        i_lo = max(0, int(math.floor(v - r - 1.0)))
        i_hi = min(h - 1, int(math.ceil(v + r + 1.0)))
        k_lo = 0 if u + r + 1.0 < bw else -1               # the copies that can reach into the image:
        k_hi = 0 if u - r - 1.0 > 0 else 1                 # the centre's, and across the seam
        for i in range(i_lo, i_hi + 1):
            dy = (i + 0.5) - v
            dy2 = dy * dy
            if not dy2 <= r2:
                continue
            half = math.sqrt(max(r2 - dy2, 0.0))
            for k in range(k_lo, k_hi + 1):
                cc = u + k * bw
                lo = np.ceil(cc - half - 0.5)
                hi = np.floor(cc + half - 0.5)
                while _inside(lo - 1.0, cc, dy2, r2):
                    lo -= 1.0
                while lo <= hi and not _inside(lo, cc, dy2, r2):
                    lo += 1.0
                while _inside(hi + 1.0, cc, dy2, r2):
                    hi += 1.0
                while hi >= lo and not _inside(hi, cc, dy2, r2):
                    hi -= 1.0
                lo = max(lo, 0.0)
                hi = min(hi, last)
                if hi < lo:
                    continue
                m = cnt[i]
                ps[i, m], pe[i, m] = int(lo), int(hi) + 1
                cnt[i] = m + 1
    q0, q1, q2 = const[0], const[1], const[2]
    for i in range(h):
        c = cnt[i]
        if c == 0:
            continue
        for a in range(1, c):                              # insertion sort by start
            sa, ea = ps[i, a], pe[i, a]
            b = a - 1
            while b >= 0 and ps[i, b] > sa:
                ps[i, b + 1], pe[i, b + 1] = ps[i, b], pe[i, b]
                b -= 1
            ps[i, b + 1], pe[i, b + 1] = sa, ea
        cur_s, cur_e = ps[i, 0], pe[i, 0]
        for a in range(1, c + 1):
            if a < c and ps[i, a] <= cur_e:                # overlapping or touching: merge
                cur_e = max(cur_e, pe[i, a])
                continue
            q0 += prefix[0, i, cur_e] - prefix[0, i, cur_s]    # paper Eq. 4 over this run
            q1 += prefix[1, i, cur_e] - prefix[1, i, cur_s]
            q2 += prefix[2, i, cur_e] - prefix[2, i, cur_s]
            if a < c:
                cur_s, cur_e = ps[i, a], pe[i, a]
    q[0], q[1], q[2] = q0, q1, q2


@njit(cache=True)
def _draw(p0, p1, u):
    acc = 0.0                                              # pta.inverse.draw_one
    acc += p0
    if u < acc:
        return _F
    acc += p1
    if u < acc:
        return _L
    return _R


@njit(cache=True)
def _goodness(q):
    """pta.inverse.goodness_one: g(F), g(L), g(R) (paper Eq. 5)."""
    return min(q[0], q[1]), min(1.0 - q[0], q[2]), min(1.0 - q[1], 1.0 - q[2])


@njit(cache=True)
def _decide(im_type, q, rng):
    """pta.inverse.decide_det_one / decide_prob_one / decide_random_one."""
    if im_type == _RANDOM:
        return _draw(2.0 / 3.0, 1.0 / 6.0, rng.random())
    q_fl, q_fr, q_lr = q[0], q[1], q[2]
    if im_type == _DET:                                    # goodness, paper Eq. 5; ties to F, L
        g0, g1, g2 = _goodness(q)
        best, best_g = _F, -np.inf
        if g0 == g0 and g0 > best_g:
            best, best_g = _F, g0
        if g1 == g1 and g1 > best_g:
            best, best_g = _L, g1
        if g2 == g2 and g2 > best_g:
            best, best_g = _R, g2
        return best
    c_fl = min(max(q_fl, 0.0), 1.0)                        # IM-PROB, paper Sect. 4.1.1
    c_fr = min(max(q_fr, 0.0), 1.0)
    c_lr = min(max(q_lr, 0.0), 1.0)
    p0, p1, p2 = c_fl * c_fr, (1.0 - c_fl) * c_lr, (1.0 - c_fr) * (1.0 - c_lr)
    total = p0 + p1 + p2
    u = rng.random()
    if not (total > 0 and math.isfinite(total)):
        return _draw(1.0 / 3.0, 1.0 / 3.0, u)
    return _draw(p0 / total, p1 / total, u)


@njit(cache=True)
def _veto_turn(prev, im_type, q, rng):
    """pta.simulate._veto_turn: the last turn's direction, else the IM's preferred turn."""
    if prev != _F:
        return prev
    if im_type == _RANDOM:
        return _L if rng.random() < 0.5 else _R
    _, g_l, g_r = _goodness(q)
    return _R if g_r > g_l else _L


@njit(cache=True)
def _turns(moves, t):
    """(left, right) turns in moves[:t]."""
    n_l, n_r = 0, 0
    for a in range(t):
        if moves[a] == _L:
            n_l += 1
        elif moves[a] == _R:
            n_r += 1
    return n_l, n_r


@njit(cache=True)
def _checked(states, moves, t, n, n_l, n_r, cr):
    """After move t - 1: a running violation's TrialEnd (pta.simulate._running_violation), _MET
    when through (pta.simulate._through), else _RUNNING."""
    if _collides(states[t], n, cr[_S_W_MAX]):
        return _COLLISION
    if n_l + n_r > cr[_S_MAX_TURNS]:
        return _TURNS
    if abs(n_l - n_r) > cr[_S_MAX_IMB]:
        return _IMBALANCE
    if cr[_S_MAX_W] == cr[_S_MAX_W] and _collides(states[t], n, cr[_S_MAX_W]):
        return _CLEARANCE
    if (cr[_S_MAX_BACK] == cr[_S_MAX_BACK] and moves[t - 1] == _F
            and _progress(moves, t, cr[_S_STEP], cr[_S_TURN], cr[_S_AXIS_DEG]) - min(cr[_S_MOUTH_M], 0.0)
            < -cr[_S_MAX_BACK]):
        return _RETREAT
    if not cr[_S_CLEAR_PX] == cr[_S_CLEAR_PX]:            # through criterion off (NaN)
        return _RUNNING
    for o in range(n):
        if not abs(states[t, o, 1]) > cr[_S_CLEAR_PX]:
            return _RUNNING
    return _MET if _end(moves, t, cr) == _MET else _RUNNING


@njit(cache=True)
def _append(states, moves, t, n, move, fm, n_l, n_r, cr):
    """Append ``move`` at step t: predict it, count its turn, check the running criteria and the
    through criterion.  Returns (t + 1, n_l, n_r, end); the caller counts the FM invocation."""
    _predict(states[t], states[t + 1], n, move, fm)
    moves[t] = move
    t += 1
    if move == _L:
        n_l += 1
    elif move == _R:
        n_r += 1
    return t, n_l, n_r, _checked(states, moves, t, n, n_l, n_r, cr)


@njit(cache=True)
def _forward_free(states, ahead, t, n, fm, cr):
    """A forward move from step t tested with the FMs into ``ahead`` (the caller counts the FM
    invocation): whether it is collision-free."""
    _predict(states[t], ahead, n, _F, fm)
    return not _collides(ahead, n, cr[_S_W_MAX])


@njit(cache=True)
def _append_forward(states, moves, t, n, ahead, n_l, n_r, cr):
    """Append a tested forward move with its state ``ahead``; returns (t + 1, end)."""
    states[t + 1] = ahead
    moves[t] = _F
    t += 1
    return t, _checked(states, moves, t, n, n_l, n_r, cr)


@njit(cache=True)
def _progress(moves, t, step_m, turn_deg, axis_deg):
    """pta.simulate.progress_m of moves[:t] along axis_deg, m."""
    heading, p = 0, 0.0
    for a in range(t):
        if moves[a] == _F:
            p += step_m * math.cos((heading * turn_deg - axis_deg) * (math.pi / 180.0))
        else:
            heading += 1 if moves[a] == _L else -1
    return p


@njit(cache=True)
def _end(moves, t, cr):
    """The end criteria of a complete sequence (pta.simulate._end_violation): its TrialEnd, or _MET."""
    if (cr[_S_MIN_PROG] == cr[_S_MIN_PROG]
            and _progress(moves, t, cr[_S_STEP], cr[_S_TURN], cr[_S_AXIS_DEG]) - cr[_S_MOUTH_M] < cr[_S_MIN_PROG]):
        return _PROGRESS
    if cr[_S_MIN_PROG] == cr[_S_MIN_PROG] and not _crossed_mouth(moves[:t], cr[_S_STEP], cr[_S_TURN],
                                                                  cr[_S_MOUTH_LINE:_S_MOUTH_LINE + 4]):
        return _PROGRESS
    if cr[_S_MAX_ROT] == cr[_S_MAX_ROT]:
        n_l, n_r = _turns(moves, t)
        if abs((n_l - n_r) * cr[_S_TURN]) > cr[_S_MAX_ROT]:
            return _NET_ROTATION
    return _MET


@njit(cache=True)
def _run(s0, fm, im, st, rng, out):
    """One run (pta.simulate.simulate_run): s0 (n, 3), fm an FmArrays, im an ImArrays, st the
    RunSettings, rng the run's generator; fills ``out`` (TrialsOut) per trial and returns
    (trials, met), or (-1, 0) when ``st.cr`` was packed for another layout than this compilation's."""
    cr = st.cr
    if cr[_S_LAYOUT] != _LAYOUT or cr[_S_SOURCE] != _SOURCE:
        return -1, 0
    max_steps, max_trials, max_im = int(cr[_S_MAX_STEPS]), int(cr[_S_MAX_TRIALS]), int(cr[_S_MAX_IM])
    from_first, alternate = cr[_S_FROM] == _FIRST, cr[_S_TURNS_RULE] == _ALTERNATE
    rot_lo, rot_hi, agree = int(cr[_S_ROT_LO]), int(cr[_S_ROT_HI]), int(cr[_S_AGREE])
    prefix = im.prefix
    n = s0.shape[0]
    states = np.empty((max_steps + 1, n, 3))
    states[0] = s0
    ahead = np.empty((n, 3))
    moves = np.zeros(max_steps, np.int64)
    first_states = np.empty((max_steps + 1, n, 3) if from_first else (0, n, 3))
    first_moves = np.zeros(max_steps if from_first else 0, np.int64)
    first_t = 0
    n_aim_max = int(cr[_S_AIM])
    aims = np.zeros((n_aim_max, 6), np.int64)
    n_aims = 0
    turn = _F                                              # the last restart's direction (F: none yet)
    q = np.empty(3)
    ps = np.empty((prefix.shape[1], 3 * n + 1), np.int64)
    pe = np.empty((prefix.shape[1], 3 * n + 1), np.int64)
    cnt = np.zeros(prefix.shape[1], np.int64)
    t = 0                                                  # length of the sequence
    met = 0
    trials = 0
    while trials < max_trials:
        n_forced, forced, n_ahead, n_forced2, forced2 = 0, _F, 0, 0, _F
        if st.partial and trials > 0:
            if from_first:
                t = first_t
            j = trials - n_aims                            # the restart's number after the aimed ones
            if j <= 0:                                     # aimed at an opening (pta.simulate.aim_restarts)
                k = aims[trials - 1, 0]
                n_forced = aims[trials - 1, 1]
                forced = _L if aims[trials - 1, 2] == 0 else _R
                n_ahead = aims[trials - 1, 3]
                n_forced2 = aims[trials - 1, 4]
                forced2 = _L if aims[trials - 1, 5] == 0 else _R
                turn = _F if j == 0 else forced            # the restarts after the aimed ones start afresh
            else:
                stage = (j - 1) // 2                       # the schedule's pair of restarts
                fixed = stage < st.sched_f.shape[0]
                if fixed:
                    k = min(int(st.sched_f[stage] * (2 * t // 3 + 1)), 2 * t // 3)
                else:
                    k = int(rng.random() * (2 * t // 3 + 1))   # branch step in {0, ..., floor(2n/3)}
                if alternate and turn != _F:
                    turn = _R if turn == _L else _L
                else:
                    turn = _L if rng.random() < 0.5 else _R
                forced = turn
                if fixed:
                    n_forced = st.sched_r[stage]
                else:
                    n_forced = rot_lo + int(rng.random() * (rot_hi - rot_lo + 1)) if rot_lo < rot_hi else rot_lo
            if from_first:                                 # the first trial's prefix, copied back
                states[:k + 1] = first_states[:k + 1]
                moves[:k] = first_moves[:k]
            t = k                                          # else the prefix states stay in place
        else:
            t = 0
            states[0] = s0                                 # FORWARD may have re-predicted it
        n_l, n_r = _turns(moves, t)
        n_fm, n_im = 0, 0
        end = _RUNNING
        for _ in range(n_forced):                          # the PARTIAL restart's rotations
            if t >= max_steps:
                break
            t, n_l, n_r, end = _append(states, moves, t, n, forced, fm, n_l, n_r, cr)
            n_fm += 1
            if end != _RUNNING:
                break
        for _ in range(n_ahead):                           # an aimed restart's steps to its opening's gate
            if end != _RUNNING or t >= max_steps:
                break
            t, n_l, n_r, end = _append(states, moves, t, n, _F, fm, n_l, n_r, cr)
            n_fm += 1
        for _ in range(n_forced2):                         # ... and its turn there onto the opening
            if end != _RUNNING or t >= max_steps:
                break
            t, n_l, n_r, end = _append(states, moves, t, n, forced2, fm, n_l, n_r, cr)
            n_fm += 1
        while end == _RUNNING and t < max_steps:
            if n_im >= max_im:                             # paper Sect. 4.1.2: stop after 300
                end = _IM_CAP
                break
            if im.kind != _RANDOM:
                _qhat_spans(states[t], n, prefix, im.const, im.circle, q, ps, pe, cnt)
            m = _decide(im.kind, q, rng)
            n_im += 1
            prev = moves[t - 1] if t > 0 else _F
            if m != _F and prev != _F and m != prev:       # the decision cancels the last turn
                if st.ao == _AO_CONTINUE:
                    m = prev
                elif st.ao == _AO_FORWARD or st.ao == _AO_FORWARD_CONTINUE:
                    t -= 1                                 # delete both turns, FM for the second
                    if prev == _L:
                        n_l -= 1
                    else:
                        n_r -= 1
                    _predict(states[t + 1], states[t], n, m, fm)
                    n_fm += 1
                    n_fm += 1                              # the tested forward
                    if _forward_free(states, ahead, t, n, fm, cr):    # a forward instead
                        t, end = _append_forward(states, moves, t, n, ahead, n_l, n_r, cr)
                    elif st.ao == _AO_FORWARD_CONTINUE:    # two turns in the first's direction
                        for _ in range(2):
                            if t >= max_steps:
                                break
                            t, n_l, n_r, end = _append(states, moves, t, n, prev, fm, n_l, n_r, cr)
                            n_fm += 1
                            if end != _RUNNING:
                                break
                    continue
            if m == _F and cr[_S_VETO] != 0.0:             # the collision veto: test F first
                n_fm += 1
                if _forward_free(states, ahead, t, n, fm, cr):
                    t, end = _append_forward(states, moves, t, n, ahead, n_l, n_r, cr)
                    continue
                m = _veto_turn(prev, im.kind, q, rng)
            t, n_l, n_r, end = _append(states, moves, t, n, m, fm, n_l, n_r, cr)
            n_fm += 1
        if end == _RUNNING:
            end = _end(moves, t, cr)
            if end == _MET and cr[_S_CLEAR_PX] == cr[_S_CLEAR_PX]:
                end = _NOT_CLEAR                           # survived, but never through
        out.moves[trials, :t] = moves[:t]
        out.length[trials] = t
        if from_first and trials == 0:
            first_states[:t + 1] = states[:t + 1]
            first_moves[:t] = moves[:t]
            first_t = t
            if st.partial and n_aim_max > 0:
                n_aims = _aim_restarts(first_moves, first_t, s0, st.aim_geom, aims)
        out.end[trials] = end
        out.fm[trials] = n_fm
        out.im[trials] = n_im
        trials += 1
        if end == _MET:
            met += 1
            if met >= agree:
                break
    return trials, met


# --------------------------------------------------------------------------- the Python side
def _fm_arrays(fm: ForwardModel) -> FmArrays:
    p = fm.params
    coef = np.zeros(8)
    if isinstance(p, PaperFM):
        kind = 0
        coef[:6] = (*p.dw, *p.dx, *p.dy)
    elif isinstance(p, GeometricFM):
        kind = 1
        c0, c1, c2 = p.y_of_w
        wv = p.w_vertex()
        coef[:] = (p.radius_m, p.step_m, p.w_offset, c0, c1, c2, 0.0 if wv is None else wv,
                   0.0 if wv is None else 1.0)
    else:
        raise TypeError(f"no compiled form for forward model {type(p).__name__}")
    rot = np.array([p.left, p.right], np.float64)
    c = fm.correction
    corr = np.zeros(5) if c is None else np.array([1.0, *c.w_from_y, *c.y_from_w])
    return FmArrays(kind, coef, rot, float(p.pan_w), corr)


def _settings_array(c: CorridorCriterion, limits: Limits, pan_w: int, mouth: Mouth = START) -> np.ndarray:
    """The ``cr`` array of the compiled run: the table's scalar settings (:func:`pta.simulate_settings.pack`),
    then the tactile threshold, ``clear_ahead_deg`` as a panorama offset (NaN: off), the layout code
    and the run's mouth (:func:`pta.simulate.mouth_of`: offset, axis)."""
    return np.concatenate([_packed(c, limits, pan_w), [float(mouth.offset_m), float(mouth.axis_deg), *mouth.line,
                                                       _SOURCE]])


def _packed(c: CorridorCriterion, limits: Limits, pan_w: int) -> np.ndarray:
    """The run-independent head of :func:`_settings_array` (the table's slots, w_max, clear_px, the
    layout code), kept for the last few (criterion, limits, pan_w, layout code) by equality: packing the table
    took about a tenth of a 14-obstacle run's compiled part, and a Simulation's settings repeat."""
    try:
        key = (c, limits, int(pan_w), LAYOUT_CODE)
        head = _PACKED.get(key)
    except TypeError:                                      # an unhashable setting: pack it every time
        key, head = None, None
    if head is None:
        head = np.concatenate([pack(c, limits), [float(limits.w_max), c.clear_px(pan_w), LAYOUT_CODE]])
        head.setflags(write=False)
        if key is not None:
            if len(_PACKED) >= 16:
                _PACKED.pop(next(iter(_PACKED)))
            _PACKED[key] = head
    return head


_PACKED: dict[tuple, np.ndarray] = {}


_NO_IM = (np.zeros((3, 1, 2)), np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0, 1571, 214, 1, 1]))


def span_arrays_of(im):
    """(prefix (3, H, W + 1), const (3,), mapping (8,)) of an IM the compiled run can evaluate, or None.

    ``im.span_arrays()`` when it has one; else the arrays of ``pta.inverse.InverseModel`` as it
    stands (``_prefix``, ``_offset``, ``blob.to_array()``), read without importing it.
    """
    if hasattr(im, "span_arrays"):
        return im.span_arrays()
    prefix, offset, blob = (getattr(im, k, None) for k in ("_prefix", "_offset", "blob"))
    if prefix is None or offset is None or not hasattr(blob, "to_array"):
        return None
    return (np.ascontiguousarray(prefix, np.float64), np.ascontiguousarray(offset, np.float64).reshape(3),
            np.asarray(blob.to_array(), np.float64).reshape(8))


# The letters of the moves 0, 1, 2 as bytes, from the reference's formatter (pta.moves.format_moves).
_LETTER_CODES = np.frombuffer(format_moves(np.arange(3)).encode("ascii"), np.uint8)
_TRIAL_ENDS = {int(e): e for e in TrialEnd}


def _trial_results(out: TrialsOut, trials: int) -> tuple[TrialResult, ...]:
    """The TrialResults of the first ``trials`` rows of ``out``: the sequences formatted all at once
    through a table of letters (the compiled run writes only the moves 0, 1, 2; format_moves one
    move at a time cost more than a 14-obstacle run's compiled part)."""
    width = out.moves.shape[1]
    text = _LETTER_CODES[out.moves[:trials]].tobytes().decode("ascii")
    lengths, ends, fms, ims = (a[:trials].tolist() for a in (out.length, out.end, out.fm, out.im))
    return tuple(TrialResult(text[i * width:i * width + lengths[i]], _TRIAL_ENDS[ends[i]], fms[i], ims[i])
                 for i in range(trials))


_warned_fallback: set[str] = set()        # IM types the fallback to the reference was logged for


def simulate_run_fast(s0, fm: ForwardModel, im, condition: Condition, rng: np.random.Generator,
                      criterion: CorridorCriterion = CorridorCriterion(),
                      limits: Limits = Limits()) -> RunResult:
    """:func:`pta.simulate.simulate_run`, compiled; the same arguments, the same result.

    The IM is evaluated in the compiled code when :func:`span_arrays_of` knows it (unused for
    RANDOM); any other IM runs the reference instead (the same result, not fast), with one
    warning line on this module's logger per IM type.
    """
    spans = None if condition.im == IMType.RANDOM else span_arrays_of(im)
    if condition.im != IMType.RANDOM and spans is None:
        name = type(im).__name__
        if name not in _warned_fallback:
            _warned_fallback.add(name)
            _log.warning("simulate_run_fast: the IM %s has no circle-span arrays (span_arrays(), or _prefix, "
                         "_offset and blob), so its runs use the scalar reference pta.simulate.simulate_run "
                         "(the same runs, not compiled)", name)
        return simulate_run(s0, fm, im, condition, rng, criterion, limits)
    s0 = np.asarray(s0, np.float64).reshape(-1, 3)
    s0 = np.ascontiguousarray(s0[~np.isnan(s0).any(axis=1)])
    mouth = mouth_of(s0, fm, criterion)
    app = approach_of(s0, fm, criterion, limits.w_max, mouth if criterion.progress_from == "mouth" else None)
    if app is not None:                                    # as the reference: the trials start where it led
        return with_approach(simulate_run_fast(app.s0, fm, im, condition, rng,
                                               dataclasses.replace(criterion, approach_mouth_m=None), limits), app)
    mt, ms = limits.max_trials, limits.max_steps
    out = TrialsOut(moves=np.zeros((mt, ms), np.uint8), length=np.zeros(mt, np.int64), end=np.zeros(mt, np.int64),
                    fm=np.zeros(mt, np.int64), im=np.zeros(mt, np.int64))
    im_arrays = ImArrays(_IM_CODE[condition.im], *(_NO_IM if spans is None else spans))
    settings = RunSettings(ao=_AO_CODE[condition.anti_oscillation], partial=condition.restart == Restart.PARTIAL,
                           cr=_settings_array(criterion, limits, fm.pan_w, mouth),
                           sched_f=np.array([f for f, _ in limits.partial_schedule], np.float64),
                           sched_r=np.array([r for _, r in limits.partial_schedule], np.int64),
                           aim_geom=aim_geometry(fm, criterion, limits))
    state = rng.bit_generator.state
    trials, met = _run(s0, _fm_arrays(fm), im_arrays, settings, rng, out)
    if trials < 0:                                         # a stale cache: compile afresh once
        _run.recompile()
        rng.bit_generator.state = state
        trials, met = _run(s0, _fm_arrays(fm), im_arrays, settings, rng, out)
    if trials < 0:
        raise RuntimeError("pta.simulate_fast: the compiled code in numba's cache was built for another layout of "
                           "pta/simulate_settings.py or another pta.simulate.aim_restarts / crossed_mouth; delete the cache (pta/__pycache__/simulate_fast.*.nbi and "
                           ".nbc, or NUMBA_CACHE_DIR's) and run again")
    results = _trial_results(out, trials)
    return RunResult(label=run_label(met >= criterion.trials_to_agree), trials=int(trials),
                     fm_invocations=int(out.fm[:trials].sum()), im_invocations=int(out.im[:trials].sum()),
                     sequence=results[-1].sequence, trial_results=results)


def spawn_generators(seed, n: int) -> list[np.random.Generator]:
    """n independent generators, one per run, from ``numpy.random.SeedSequence(seed)``."""
    return [np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(n)]


def simulate_runs(s0_batch, fm: ForwardModel, im, condition: Condition, rngs,
                  criterion: CorridorCriterion = CorridorCriterion(),
                  limits: Limits = Limits()) -> list[RunResult]:
    """Many runs side by side: s0_batch a sequence of (n_obstacles_i, 3) initial states, rngs one
    generator per run (see :func:`spawn_generators`).  Run i equals
    ``simulate_run(s0_batch[i], ..., rngs[i])``.  Parallelism over cores is the caller's (joblib)."""
    s0_batch = list(s0_batch)
    rngs = list(rngs)
    if len(rngs) != len(s0_batch):
        raise ValueError(f"rngs: one generator per run needed, got {len(rngs)} for {len(s0_batch)} runs")
    return [simulate_run_fast(s, fm, im, condition, g, criterion, limits) for s, g in zip(s0_batch, rngs)]
