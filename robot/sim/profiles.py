"""The simulated world's profiles: ``clean`` (exact geometry, today's camera) and ``lab`` (as rough
as the paper's lab camera and robot; issue 23).

``camera.sim.profile`` and ``sim.profile`` pick a profile; each effect is its own key under
``camera.sim.effects`` and ``sim.effects``.  A key left ``null`` takes the profile's value (every
effect is off under ``clean``); a number overrides it, so ``0`` switches one effect off under
``lab`` and a value switches it on under ``clean``.  With every effect off the frame and the motion
are the clean ones bit for bit (tests/sim/test_profiles.py).  docs/simulated-world.md Sect. 12
says what each effect does and what it does to the paper's statistics.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

PROFILES = ("clean", "lab")


@dataclass(frozen=True)
class CameraEffects:
    """The camera effects resolved for a profile (robot/sim/omnicam.py applies them)."""

    interlace_px: float = 0.0      # s.d. of the odd field's horizontal offset against the even one, per frame [px]
    chroma: str = "none"           # chroma subsampling of the capture: none | 420 | 411
    vignette: float = 0.0          # relative brightness lost at the mirror's rim (r_out), falling as r^2
    light_field: float = 0.0       # amplitude of the room's smooth light field (relative gain)
    light_drift: float = 0.0       # amplitude of the through-the-day change of the room's light (relative gain)
    shading: float = 0.0           # extra Lambert contrast of the cylinders' side walls
    highlight: float = 0.0         # specular highlight on the cylinders (fraction of white)
    floor_shadow: float = 0.0      # darkening at the centre of an obstacle's soft floor shadow
    hue_sd_deg: float = 0.0        # per-obstacle s.d. of the paint's hue [deg of 360]
    sat_sd: float = 0.0            # per-obstacle relative s.d. of the paint's saturation
    size_sd: float = 0.0           # per-obstacle relative s.d. of the drawn radius
    height_sd: float = 0.0         # per-obstacle relative s.d. of the drawn height
    tilt_deg: float = 0.0          # the camera's tilt off vertical [deg]
    mirror_offset_px: float = 0.0  # the mirror centre's offset in the frame from camera.sim.mirror's [px]
    distractors: int = 0           # floor patches and low wall posters in the obstacles' hues
    day_frames: int = 3000         # frames in one simulated day (period of the light's drift)
    seed: int = 0                  # seed of the effects' draws (directions, phases, paint, per-frame jitter)

    @property
    def any(self) -> bool:
        return any(getattr(self, f.name) not in (0, 0.0, "none") for f in dataclasses.fields(self)
                   if f.name not in ("day_frames", "seed"))


@dataclass(frozen=True)
class MotionEffects:
    """The robot-motion effects resolved for a profile (robot/sim/world.py applies them)."""

    slip_prob: float = 0.0         # probability that a motion slips (a larger error on top of the normal noise)
    slip_sd: float = 0.0           # relative s.d. of a slip's extra error
    forward_bias: float = 0.0      # relative bias of the executed forward distance
    turn_bias: float = 0.0         # relative bias of the executed turn

    @property
    def any(self) -> bool:
        return any(getattr(self, f.name) != 0 for f in dataclasses.fields(self))


# The lab profile's values, calibrated against the paper's statistics (docs/simulated-world.md Sect. 12).
LAB_CAMERA = CameraEffects(interlace_px=0.5, chroma="420", vignette=0.25, light_field=0.15, light_drift=0.10,
                           shading=0.30, highlight=0.25, floor_shadow=0.35, hue_sd_deg=4.0, sat_sd=0.06,
                           size_sd=0.02, height_sd=0.06, tilt_deg=0.4, mirror_offset_px=3.0, distractors=6)
LAB_MOTION = MotionEffects(slip_prob=0.05, slip_sd=0.25, forward_bias=-0.03, turn_bias=0.02)
CLEAN_CAMERA, CLEAN_MOTION = CameraEffects(), MotionEffects()


def _resolve(profile: str, given, clean, lab):
    base = lab if profile == "lab" else clean
    if profile not in PROFILES:
        raise ValueError(f"profile {profile!r} is not one of {', '.join(PROFILES)}")
    over = {f.name: getattr(given, f.name) for f in dataclasses.fields(given)
            if getattr(given, f.name) is not None and hasattr(base, f.name)}
    return dataclasses.replace(base, **over)


def camera_effects(sim_cam_cfg) -> CameraEffects:
    """The camera effects of a robot.config.SimCameraConfig: its profile's values, with every
    ``effects`` key that is not null in their place."""
    return _resolve(sim_cam_cfg.profile, sim_cam_cfg.effects, CLEAN_CAMERA, LAB_CAMERA)


def motion_effects(sim_cfg) -> MotionEffects:
    """The motion effects of a robot.config.SimRobotConfig (its profile, ``effects`` keys over it)."""
    return _resolve(sim_cfg.profile, sim_cfg.effects, CLEAN_MOTION, LAB_MOTION)
