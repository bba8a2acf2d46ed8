"""Compiled twin of :mod:`pta.simulate` (numba): the same runs, draw for draw, much faster.

:func:`simulate_run_fast` takes the same arguments as :func:`pta.simulate.simulate_run` and
returns the same :class:`~pta.simulate.RunResult` (sequences, labels, counts, trial ends); the
tests hold it to the reference on random states in all 24 conditions.  The whole run (IM,
visual and tactile FM, anti-oscillation, collision veto, restart, criteria) is one compiled call; under
PARTIAL the new trial's prefix states are the previous trial's, left in place in one state
buffer (nothing recomputed, nothing copied), or, when it branches from the first trial, copied
back from a second buffer that keeps the first trial's sequence and states.  Draws come from the run's own
``numpy.random.Generator``, which numba advances in place (``rng.random()``, as the reference).

The IM is evaluated inside the compiled code when it is a *circle-span IM*: each module is
linear in a binary blob image (paper Eq. 4), and the blob image is a union of circles, so
q_k = const_k + sum over the covered pixels of beta_k, summed row by row as differences of
per-row prefix sums of beta over the union of the circles' spans (a pixel covered twice
counts once).  :class:`CircleSpanIM` holds those arrays and gives the numpy ``qhat`` of the
same image (drawn, then the dot product), so it also serves the reference.  An IM that
:func:`span_arrays_of` does not know falls back to the reference (correct, not fast).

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

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from pta.forward import ForwardModel, GeometricFM, PaperFM
from pta.moves import format_moves
from pta.simulate import (AntiOscillation, Condition, CorridorCriterion, IMType, Limits, PartialFrom, PartialTurns,
                          Restart, RunResult, TrialEnd, TrialResult, run_label, simulate_run)

__all__ = ["CircleSpanIM", "span_arrays_of", "simulate_run_fast", "simulate_runs", "spawn_generators"]

_IM_CODE = {IMType.DET: 0, IMType.PROB: 1, IMType.RANDOM: 2}
_AO_CODE = {AntiOscillation.NONE: 0, AntiOscillation.CONTINUE: 1, AntiOscillation.FORWARD: 2,
            AntiOscillation.FORWARD_CONTINUE: 3}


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
def _predict(src, dst, n, move, kind, coef, rot, pan_w, corr):
    """ForwardModel.predict_one for every obstacle: src (n, 3) -> dst (n, 3)."""
    for o in range(n):
        w, x, y = src[o, 0], src[o, 1], src[o, 2]
        if move == 0:
            if kind == 0:                                  # PaperFM, paper Sect. 3.2.1 Eqs. 2-3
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
            dw, dx, dy = rot[move - 1, 0], rot[move - 1, 1], rot[move - 1, 2]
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
    from the sqrt guess and are settled by the same pixel-centre test."""
    a, b, c, scale, pan_w, pan_h, bw, bh = (mapping[0], mapping[1], mapping[2], mapping[3],
                                            mapping[4], mapping[5], mapping[6], mapping[7])
    h = prefix.shape[1]
    w_img = prefix.shape[2] - 1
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
        v = (y + 0.5 * hh) * sy
        r = 0.5 * scale * sx * max(w, 0.0)
        r2 = r * r
        i_lo = max(0, int(math.floor(v - r - 1.0)))
        i_hi = min(h - 1, int(math.ceil(v + r + 1.0)))
        for i in range(i_lo, i_hi + 1):
            dy = (i + 0.5) - v
            dy2 = dy * dy
            if not dy2 <= r2:
                continue
            half = math.sqrt(max(r2 - dy2, 0.0))
            for k in (-1.0, 0.0, 1.0):
                if (k < 0 and u + r + 1.0 < bw) or (k > 0 and u - r - 1.0 > 0):
                    continue                               # this copy cannot reach into the image
                cc = u + k * bw
                lo = math.ceil(cc - half - 0.5)
                hi = math.floor(cc + half - 0.5)
                while _inside(lo - 1.0, cc, dy2, r2):
                    lo -= 1.0
                while lo <= hi and not _inside(lo, cc, dy2, r2):
                    lo += 1.0
                while _inside(hi + 1.0, cc, dy2, r2):
                    hi += 1.0
                while hi >= lo and not _inside(hi, cc, dy2, r2):
                    hi -= 1.0
                lo = max(lo, 0.0)
                hi = min(hi, w_img - 1.0)
                if hi < lo:
                    continue
                ps[i, cnt[i]], pe[i, cnt[i]] = int(lo), int(hi) + 1
                cnt[i] += 1
    q[0], q[1], q[2] = const[0], const[1], const[2]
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
            for k in range(3):                             # paper Eq. 4 over this run
                q[k] += prefix[k, i, cur_e] - prefix[k, i, cur_s]
            if a < c:
                cur_s, cur_e = ps[i, a], pe[i, a]


@njit(cache=True)
def _draw(p0, p1, u):
    acc = 0.0                                              # pta.inverse.draw_one
    acc += p0
    if u < acc:
        return 0
    acc += p1
    if u < acc:
        return 1
    return 2


@njit(cache=True)
def _goodness(q):
    """pta.inverse.goodness_one: g(F), g(L), g(R) (paper Eq. 5)."""
    return min(q[0], q[1]), min(1.0 - q[0], q[2]), min(1.0 - q[1], 1.0 - q[2])


@njit(cache=True)
def _decide(im_type, q, rng):
    """pta.inverse.decide_det_one / decide_prob_one / decide_random_one."""
    if im_type == 2:
        return _draw(2.0 / 3.0, 1.0 / 6.0, rng.random())
    q_fl, q_fr, q_lr = q[0], q[1], q[2]
    if im_type == 0:                                       # goodness, paper Eq. 5; ties to F, L
        g0, g1, g2 = _goodness(q)
        best, best_g = 0, -np.inf
        if g0 == g0 and g0 > best_g:
            best, best_g = 0, g0
        if g1 == g1 and g1 > best_g:
            best, best_g = 1, g1
        if g2 == g2 and g2 > best_g:
            best, best_g = 2, g2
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


# The criterion, the tactile threshold and the collision veto (1.0 on, 0.0 off) as one float
# array ``cr`` (NaN: an extra that is off), laid out by :func:`_criterion_array`:
W_MAX, MAX_TURNS, MAX_IMB, MAX_W, MAX_BACK, CLEAR, MIN_PROG, MAX_ROT, STEP, TURN, VETO = range(11)


@njit(cache=True)
def _veto_turn(prev, im_type, q, rng):
    """pta.simulate._veto_turn: the last turn's direction, else the IM's preferred turn."""
    if prev != 0:
        return prev
    if im_type == 2:
        return 1 if rng.random() < 0.5 else 2
    _, g1, g2 = _goodness(q)
    return 2 if g2 > g1 else 1


@njit(cache=True)
def _turns(moves, t):
    """(left, right) turns in moves[:t]."""
    n_l, n_r = 0, 0
    for a in range(t):
        if moves[a] == 1:
            n_l += 1
        elif moves[a] == 2:
            n_r += 1
    return n_l, n_r


@njit(cache=True)
def _checked(states, moves, t, n, n_l, n_r, cr):
    """After move t - 1: a running violation's code (pta.simulate._running_violation), 0 when
    through (pta.simulate._through), else -1."""
    if _collides(states[t], n, cr[W_MAX]):
        return 1
    if n_l + n_r > cr[MAX_TURNS]:
        return 2
    if abs(n_l - n_r) > cr[MAX_IMB]:
        return 3
    if cr[MAX_W] == cr[MAX_W] and _collides(states[t], n, cr[MAX_W]):
        return 4
    if (cr[MAX_BACK] == cr[MAX_BACK] and moves[t - 1] == 0
            and _progress(moves, t, cr[STEP], cr[TURN]) < -cr[MAX_BACK]):
        return 9
    if not cr[CLEAR] == cr[CLEAR]:
        return -1
    for o in range(n):
        if not abs(states[t, o, 1]) > cr[CLEAR]:
            return -1
    return 0 if _end(moves, t, cr) == 0 else -1


@njit(cache=True)
def _append(states, moves, t, n, move, kind, coef, rot, pan_w, corr, n_l, n_r, cr):
    """Append ``move`` at step t: predict it, count its turn, check the running criteria and the
    through criterion.  Returns (t + 1, n_l, n_r, end); the caller counts the FM invocation."""
    _predict(states[t], states[t + 1], n, move, kind, coef, rot, pan_w, corr)
    moves[t] = move
    t += 1
    if move == 1:
        n_l += 1
    elif move == 2:
        n_r += 1
    return t, n_l, n_r, _checked(states, moves, t, n, n_l, n_r, cr)


@njit(cache=True)
def _forward_free(states, ahead, t, n, kind, coef, rot, pan_w, corr, cr):
    """A forward move from step t tested with the FMs into ``ahead`` (the caller counts the FM
    invocation): whether it is collision-free."""
    _predict(states[t], ahead, n, 0, kind, coef, rot, pan_w, corr)
    return not _collides(ahead, n, cr[W_MAX])


@njit(cache=True)
def _append_forward(states, moves, t, n, ahead, n_l, n_r, cr):
    """Append a tested forward move with its state ``ahead``; returns (t + 1, end)."""
    states[t + 1] = ahead
    moves[t] = 0
    t += 1
    return t, _checked(states, moves, t, n, n_l, n_r, cr)


@njit(cache=True)
def _progress(moves, t, step_m, turn_deg):
    """pta.simulate.progress_m of moves[:t], m."""
    heading, p = 0, 0.0
    for a in range(t):
        if moves[a] == 0:
            p += step_m * math.cos(heading * turn_deg * (math.pi / 180.0))
        else:
            heading += 1 if moves[a] == 1 else -1
    return p


@njit(cache=True)
def _end(moves, t, cr):
    """The end criteria of a complete sequence: end code, or 0 (met)."""
    if cr[MIN_PROG] == cr[MIN_PROG] and _progress(moves, t, cr[STEP], cr[TURN]) < cr[MIN_PROG]:
        return 6
    if cr[MAX_ROT] == cr[MAX_ROT]:
        n_l, n_r = _turns(moves, t)
        if abs((n_l - n_r) * cr[TURN]) > cr[MAX_ROT]:
            return 7
    return 0


@njit(cache=True)
def _run(s0, kind, coef, rot, pan_w, corr, im_type, prefix, const, circle, ao, partial,
         from_first, alternate, rot_lo, rot_hi, sched_f, sched_r,
         cr, agree, max_steps, max_trials, max_im, rng,
         out_moves, out_len, out_end, out_fm, out_im):
    """One run (pta.simulate.simulate_run); fills out_* per trial, returns (trials, met)."""
    n = s0.shape[0]
    states = np.empty((max_steps + 1, n, 3))
    states[0] = s0
    ahead = np.empty((n, 3))
    moves = np.zeros(max_steps, np.int64)
    first_states = np.empty((max_steps + 1, n, 3) if from_first else (0, n, 3))
    first_moves = np.zeros(max_steps if from_first else 0, np.int64)
    first_t = 0
    turn = 0                                               # the last restart's direction
    q = np.empty(3)
    ps = np.empty((prefix.shape[1], 3 * n + 1), np.int64)
    pe = np.empty((prefix.shape[1], 3 * n + 1), np.int64)
    cnt = np.zeros(prefix.shape[1], np.int64)
    t = 0                                                  # length of the sequence
    met = 0
    trials = 0
    while trials < max_trials:
        n_forced, forced = 0, 0
        if partial and trials > 0:
            if from_first:
                t = first_t
            stage = (trials - 1) // 2                      # the schedule's pair of restarts
            fixed = stage < sched_f.shape[0]
            if fixed:
                k = min(int(sched_f[stage] * (2 * t // 3 + 1)), 2 * t // 3)
            else:
                k = int(rng.random() * (2 * t // 3 + 1))   # branch step in {0, ..., floor(2n/3)}
            if alternate and turn != 0:
                turn = 2 if turn == 1 else 1
            else:
                turn = 1 if rng.random() < 0.5 else 2
            forced = turn
            if fixed:
                n_forced = sched_r[stage]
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
        fm, im = 0, 0
        end = -1
        for _ in range(n_forced):                          # the PARTIAL restart's rotations
            if t >= max_steps:
                break
            t, n_l, n_r, end = _append(states, moves, t, n, forced, kind, coef, rot, pan_w, corr, n_l, n_r, cr)
            fm += 1
            if end >= 0:
                break
        while end < 0 and t < max_steps:
            if im >= max_im:                               # paper Sect. 4.1.2: stop after 300
                end = 5
                break
            if im_type != 2:
                _qhat_spans(states[t], n, prefix, const, circle, q, ps, pe, cnt)
            m = _decide(im_type, q, rng)
            im += 1
            prev = moves[t - 1] if t > 0 else 0
            if m != 0 and prev != 0 and m != prev:         # the decision cancels the last turn
                if ao == 1:
                    m = prev
                elif ao >= 2:
                    t -= 1                                 # delete both turns, FM for the second
                    if prev == 1:
                        n_l -= 1
                    else:
                        n_r -= 1
                    _predict(states[t + 1], states[t], n, m, kind, coef, rot, pan_w, corr)
                    fm += 1
                    fm += 1                                # the tested forward
                    if _forward_free(states, ahead, t, n, kind, coef, rot, pan_w, corr, cr):  # a forward instead
                        t, end = _append_forward(states, moves, t, n, ahead, n_l, n_r, cr)
                    elif ao == 3:                          # two turns in the first's direction
                        for _ in range(2):
                            if t >= max_steps:
                                break
                            t, n_l, n_r, end = _append(states, moves, t, n, prev, kind, coef, rot, pan_w, corr,
                                                       n_l, n_r, cr)
                            fm += 1
                            if end >= 0:
                                break
                    continue
            if m == 0 and cr[VETO] != 0.0:                 # the collision veto: test F first
                fm += 1
                if _forward_free(states, ahead, t, n, kind, coef, rot, pan_w, corr, cr):
                    t, end = _append_forward(states, moves, t, n, ahead, n_l, n_r, cr)
                    continue
                m = _veto_turn(prev, im_type, q, rng)
            t, n_l, n_r, end = _append(states, moves, t, n, m, kind, coef, rot, pan_w, corr, n_l, n_r, cr)
            fm += 1
        if end < 0:
            end = _end(moves, t, cr)
            if end == 0 and cr[CLEAR] == cr[CLEAR]:
                end = 8                                    # survived, but never through
        out_moves[trials, :t] = moves[:t]
        out_len[trials] = t
        if from_first and trials == 0:
            first_states[:t + 1] = states[:t + 1]
            first_moves[:t] = moves[:t]
            first_t = t
        out_end[trials] = end
        out_fm[trials] = fm
        out_im[trials] = im
        trials += 1
        if end == 0:
            met += 1
            if met >= agree:
                break
    return trials, met


# --------------------------------------------------------------------------- the Python side
def _fm_arrays(fm: ForwardModel):
    p = fm.params
    coef = np.zeros(8)
    if isinstance(p, PaperFM):
        kind = 0
        coef[:6] = (*p.dw, *p.dx, *p.dy)
    elif isinstance(p, GeometricFM):
        kind = 1
        c0, c1, c2 = p.y_of_w
        wv = p._w_vertex()
        coef[:] = (p.radius_m, p.step_m, p.w_offset, c0, c1, c2, 0.0 if wv is None else wv,
                   0.0 if wv is None else 1.0)
    else:
        raise TypeError(f"no compiled form for forward model {type(p).__name__}")
    rot = np.array([p.left, p.right], np.float64)
    c = fm.correction
    corr = np.zeros(5) if c is None else np.array([1.0, *c.w_from_y, *c.y_from_w])
    return kind, coef, rot, float(p.pan_w), corr


def _off(v) -> float:
    return math.nan if v is None else float(v)


def _criterion_array(c: CorridorCriterion, limits: Limits, pan_w: int) -> np.ndarray:
    """The ``cr`` array of the compiled checks (layout: W_MAX ... VETO above)."""
    cr = np.empty(11)
    cr[W_MAX], cr[MAX_TURNS], cr[MAX_IMB] = float(limits.w_max), c.max_turns, c.max_turn_imbalance
    cr[MAX_W], cr[MAX_BACK] = _off(c.max_w_px), _off(c.max_retreat_m)
    cr[CLEAR], cr[MIN_PROG], cr[MAX_ROT] = c.clear_px(pan_w), _off(c.min_progress_m), _off(c.max_net_rotation_deg)
    cr[STEP], cr[TURN] = c.step_m, c.turn_deg
    cr[VETO] = 1.0 if limits.collision_veto else 0.0
    return cr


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


def simulate_run_fast(s0, fm: ForwardModel, im, condition: Condition, rng: np.random.Generator,
                      criterion: CorridorCriterion = CorridorCriterion(),
                      limits: Limits = Limits()) -> RunResult:
    """:func:`pta.simulate.simulate_run`, compiled; the same arguments, the same result.

    The IM is evaluated in the compiled code when :func:`span_arrays_of` knows it (unused for
    RANDOM); any other IM runs the reference instead (the same result, not fast).
    """
    spans = None if condition.im == IMType.RANDOM else span_arrays_of(im)
    if condition.im != IMType.RANDOM and spans is None:
        return simulate_run(s0, fm, im, condition, rng, criterion, limits)
    s0 = np.asarray(s0, np.float64).reshape(-1, 3)
    s0 = np.ascontiguousarray(s0[~np.isnan(s0).any(axis=1)])
    kind, coef, rot, pan_w, corr = _fm_arrays(fm)
    prefix, const, circle = _NO_IM if spans is None else spans
    mt, ms = limits.max_trials, limits.max_steps
    out_moves = np.zeros((mt, ms), np.uint8)
    out_len = np.zeros(mt, np.int64)
    out_end = np.zeros(mt, np.int64)
    out_fm = np.zeros(mt, np.int64)
    out_im = np.zeros(mt, np.int64)
    c = criterion
    trials, met = _run(s0, kind, coef, rot, pan_w, corr, _IM_CODE[condition.im], prefix, const, circle,
                       _AO_CODE[condition.anti_oscillation], condition.restart == Restart.PARTIAL,
                       limits.partial_from == PartialFrom.FIRST, limits.partial_turns == PartialTurns.ALTERNATE,
                       int(limits.partial_rotations[0]), int(limits.partial_rotations[1]),
                       np.array([f for f, _ in limits.partial_schedule], np.float64),
                       np.array([r for _, r in limits.partial_schedule], np.int64),
                       _criterion_array(c, limits, fm.pan_w), int(c.trials_to_agree), int(ms), int(mt),
                       int(limits.max_im_invocations), rng, out_moves, out_len, out_end, out_fm, out_im)
    results = tuple(TrialResult(format_moves(out_moves[i, :out_len[i]]), TrialEnd(int(out_end[i])),
                                int(out_fm[i]), int(out_im[i])) for i in range(trials))
    return RunResult(label=run_label(met >= c.trials_to_agree), trials=int(trials),
                     fm_invocations=int(out_fm[:trials].sum()), im_invocations=int(out_im[:trials].sum()),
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
