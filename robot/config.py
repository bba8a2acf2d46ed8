"""config.yaml -> frozen, validated dataclasses.

Every parameter lives in one section dataclass below, with its default; the ``simulate``
section's criterion and limits keys come from the table in pta/simulate_settings.py (our
values; the paper's are the profile data/config-paper.yaml).  :func:`load_config` reads a
YAML file with ``yaml.safe_load`` and refuses, with one line naming the file, the key path
and the bad value, any unknown key, any value of the wrong type and any value out of range.

A field's range and its one-line description are kept in ``field(metadata=...)``:
``_f(default, "what it is", lo=..., hi=..., choices=...)``.
"""
from __future__ import annotations

import dataclasses
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

import yaml

from pta.simulate_settings import SETTINGS as SIMULATE_SETTINGS
from robot.errors import ConfigError
from robot.files.yamlfile import read_yaml

DEFAULT_CONFIG = Path(__file__).resolve().parent.parent / "config.yaml"


def _f(default: Any, doc: str, lo: float | None = None, hi: float | None = None,
       choices: tuple | None = None):
    """A config field with its default, a one-line description and its allowed range."""
    meta = {"doc": doc, "lo": lo, "hi": hi, "choices": choices}
    if isinstance(default, (list, dict)):
        raise TypeError("use tuples for sequence defaults")
    return field(default=default, metadata=meta)


def _fd(factory, doc: str):
    """A config field whose default is built by ``factory`` (nested sections, mappings)."""
    return field(default_factory=factory, metadata={"doc": doc, "lo": None, "hi": None, "choices": None})


# --------------------------------------------------------------------------- sections
@dataclass(frozen=True)
class RobotConfig:
    """The P2OS link to the Pioneer (robot/p2os)."""

    port: str = _f("sim://", "pyserial URL: /dev/ttyUSB0, socket://host:8101, or sim:// (in-process simulator)")
    baud: int = _f(9600, "serial speed of the HOST port (ignored for sockets)",
                   choices=(9600, 19200, 38400, 57600, 115200))
    sync_tries: int = _f(3, "SYNC0/1/2 attempts per step before giving up", lo=1, hi=50)
    sync_timeout_s: float = _f(1.0, "wait for each SYNC echo", lo=0.05, hi=10.0)
    send_config: bool = _f(True, "request the CONFIG packet after OPEN (optional on a real robot)")
    keepalive_s: float = _f(0.5, "send a command at least this often while connected", lo=0.05, hi=1.9)
    link_timeout_s: float = _f(2.0, "no SIP for this long means the link is lost", lo=0.3, hi=30.0)
    reconnect_initial_s: float = _f(0.5, "first back-off before reconnecting after link loss", lo=0.01, hi=60.0)
    reconnect_max_s: float = _f(8.0, "longest back-off between reconnection attempts", lo=0.01, hi=600.0)
    time_scale: float = _f(1.0, "the robot's clock runs this many times faster than the wall: 1 for a real robot; "
                                "a simulated Pioneer behind a pty or socket run faster (make soak): the driver's "
                                "keep-alive and timeouts are divided by it (robot/sim/clock.py)", lo=0.1, hi=100.0)
    trans_speed_mm_s: int = _f(300, "SETV: top speed of MOVE", lo=10, hi=2200)
    rot_speed_deg_s: int = _f(60, "SETRV: top turn rate of DHEAD", lo=5, hi=500)
    move_tolerance_mm: float = _f(10.0, "a MOVE is done within this distance of its target", lo=0.5, hi=100.0)
    turn_tolerance_deg: float = _f(2.0, "a DHEAD is done within this angle of its target", lo=0.1, hi=20.0)
    stopped_cycles: int = _f(3, "SIP cycles the robot must be stopped for a motion to count as done", lo=1, hi=50)
    motion_timeout_s: float = _f(10.0, "a motion not done after this long is stopped and raises", lo=0.5, hi=120.0)
    step_mm: int = _f(100, "one forward movement (paper Sect. 2.1: ca. 10 cm)", lo=10, hi=1000)
    turn_deg: int = _f(15, "one rotation (paper Sect. 2.1: ca. 15 degrees)", lo=1, hi=90)


@dataclass(frozen=True)
class SimMotionEffectsConfig:
    """The simulated robot's motion effects beyond forward_noise/turn_noise (robot/sim/profiles.py); null = the
    value of sim.profile."""

    slip_prob: float | None = _f(None, "wheel slip: probability that a motion slips", lo=0.0, hi=1.0)
    slip_sd: float | None = _f(None, "wheel slip: relative s.d. of a slip's extra error", lo=0.0, hi=1.0)
    forward_bias: float | None = _f(None, "relative bias of the executed forward distance", lo=-0.5, hi=0.5)
    turn_bias: float | None = _f(None, "relative bias of the executed turn", lo=-0.5, hi=0.5)


@dataclass(frozen=True)
class SimRobotConfig:
    """The simulated Pioneer (robot/sim): the robot side of P2OS and its kinematics."""

    name: str = _f("pta-sim", "robot name sent in the SYNC2 reply")
    subtype: str = _f("p3dx-sh", "robot subtype sent in the SYNC2 reply", choices=("p3dx-sh", "p3dx"))
    sip_cycle_s: float = _f(0.1, "SIP period once OPEN", lo=0.01, hi=1.0)
    watchdog_s: float = _f(2.0, "motion stops after this long without a command (real ARCOS)", lo=0.2, hi=60.0)
    battery_v: float = _f(13.0, "battery voltage reported in SIPs", lo=0.0, hi=25.5)
    trans_vel_max_mm_s: int = _f(400, "top translational speed until SETV says otherwise", lo=10, hi=2200)
    trans_accel_mm_s2: int = _f(300, "translational acceleration and deceleration", lo=10, hi=5000)
    rot_vel_max_deg_s: int = _f(100, "top rotational speed until SETRV says otherwise", lo=5, hi=500)
    rot_accel_deg_s2: int = _f(100, "rotational acceleration and deceleration", lo=5, hi=2000)
    e_stop_decel_mm_s2: int = _f(2000, "deceleration of E_STOP", lo=100, hi=20000)
    forward_fraction: float = _f(0.77, "true forward distance / odometry distance (docs/simulated-world.md Sect. 8)",
                                 lo=0.1, hi=1.5)
    turn_fraction: float = _f(0.9133, "true turn / odometry turn (paper Sect. 3.2.1: 13.7 of 15 degrees)",
                              lo=0.1, hi=1.5)
    forward_noise: float = _f(0.03, "relative s.d. of the true forward distance per step", lo=0.0, hi=0.5)
    turn_noise: float = _f(0.03, "relative s.d. of the true turn per step", lo=0.0, hi=0.5)
    faults: str = _f("", "fault injection spec, e.g. 'garbage=0.01,checksum=0.01,drop=0.05' (see robot/sim/faults.py)")
    seed: int = _f(0, "seed of the simulator's noise and faults", lo=0)
    time_scale: float = _f(1.0, "simulated seconds per wall-clock second; > 1 runs the in-process simulated robot "
                                "faster than real time (robot/sim/clock.py)", lo=0.1, hi=100.0)
    profile: str = _f("lab", "lab: wheel slip and bias as well as forward_noise and turn_noise (sim.effects); "
                             "clean: forward_noise and turn_noise alone (data/config-clean.yaml)",
                      choices=("clean", "lab"))
    effects: SimMotionEffectsConfig = _fd(SimMotionEffectsConfig, "the motion effects, each null = the profile's "
                                                                   "value")


@dataclass(frozen=True)
class WorldConfig:
    """The simulated world (robot/sim/world.py) and the passability referee."""

    arrangement: str = _f("data/arrangements/experiment/corridor-01.yaml",
                          "arrangement the simulated robot starts in (relative to the project root)")
    obstacle_diameter_m: float = _f(0.40, "obstacle cylinder diameter (paper Sect. 2.1)", lo=0.05, hi=2.0)
    obstacle_height_m: float = _f(0.30, "obstacle cylinder height (paper Sect. 2.1)", lo=0.05, hi=2.0)
    robot_radius_m: float = _f(0.25, "Pioneer body radius for collisions", lo=0.05, hi=1.0)
    passage_disc_m: float = _f(0.70, "disc that must fit through a gap for 'corridor' (docs/design.md, Files)", lo=0.1, hi=3.0)


@dataclass(frozen=True)
class CalibrationConfig:
    """Where the mirror sits in the raw frame (robot calibrate prints these)."""

    cx: float = _f(361.3, "raw image centre, x (px, continuous coordinates): python -m robot calibrate's on the "
                          "default (lab) camera, 3 px off the mirror's nominal 360.0", lo=0.0, hi=4096.0)
    cy: float = _f(285.3, "raw image centre, y (px): calibrate's (nominal 288.0)", lo=0.0, hi=4096.0)
    r_in: float = _f(36.0, "inner radius of the mirror annulus (px)", lo=0.0, hi=2048.0)
    r_out: float = _f(250.0, "outer radius of the mirror annulus (px)", lo=1.0, hi=2048.0)
    forward_deg: float = _f(0.0, "direction of the robot's forward in the raw image, clockwise from up", lo=-360.0,
                            hi=360.0)
    left_on_right: bool = _f(True, "mirror orientation: the robot's left appears on the raw image's right")
    tilt_deg: float = _f(0.44, "the camera's tilt off vertical, degrees: python -m robot calibrate's on the default "
                               "(lab) camera; the panorama is unfolded as an upright camera's, through camera.sim's "
                               "projection (xi, f_px); 0 = upright", lo=0.0, hi=10.0)
    tilt_toward_deg: float = _f(7.0, "the image direction the camera leans towards, degrees clockwise from up "
                                     "(calibrate's)", lo=-360.0, hi=360.0)


@dataclass(frozen=True)
class SimCameraEffectsConfig:
    """The rendered camera's lab effects (robot/sim/profiles.py); null = the value of camera.sim.profile."""

    interlace_px: float | None = _f(None, "PAL interlacing: s.d. of the odd field's horizontal offset per frame, px",
                                    lo=0.0, hi=10.0)
    chroma: str | None = _f(None, "chroma subsampling of the capture (through YCrCb)", choices=("none", "420", "411"))
    vignette: float | None = _f(None, "vignetting: relative brightness lost at the mirror's rim (falls as r^2)",
                                lo=0.0, hi=0.9)
    light_field: float | None = _f(None, "uneven light: amplitude of the room's smooth gain field", lo=0.0, hi=0.9)
    light_drift: float | None = _f(None, "light through the day: amplitude of the room light's slow change "
                                         "(period day_frames)", lo=0.0, hi=0.9)
    shading: float | None = _f(None, "extra Lambert contrast of the cylinders (normal vs light direction)", lo=0.0,
                               hi=0.7)
    highlight: float | None = _f(None, "specular highlight on the cylinders, fraction of white", lo=0.0, hi=1.0)
    floor_shadow: float | None = _f(None, "darkening at the centre of an obstacle's soft floor shadow", lo=0.0,
                                    hi=0.9)
    hue_sd_deg: float | None = _f(None, "per-obstacle s.d. of the paint's hue, degrees of 360", lo=0.0, hi=30.0)
    sat_sd: float | None = _f(None, "per-obstacle relative s.d. of the paint's saturation", lo=0.0, hi=0.5)
    size_sd: float | None = _f(None, "per-obstacle relative s.d. of the drawn radius (drawing only: contact uses "
                                     "world.obstacle_diameter_m)", lo=0.0, hi=0.3)
    height_sd: float | None = _f(None, "per-obstacle relative s.d. of the drawn height", lo=0.0, hi=0.3)
    tilt_deg: float | None = _f(None, "the camera's tilt off vertical, degrees (its direction from the seed)",
                                lo=0.0, hi=10.0)
    mirror_offset_px: float | None = _f(None, "the mirror centre's offset in the frame from camera.sim.mirror's "
                                              "(and so from the default camera.calibration), px (its direction from "
                                              "the seed)", lo=0.0, hi=50.0)
    distractors: int | None = _f(None, "floor patches and low wall posters in the obstacles' hues", lo=0, hi=100)
    day_frames: int = _f(3000, "frames in one simulated day: the period of light_drift", lo=1, hi=10 ** 9)
    seed: int = _f(0, "seed of the effects' draws: directions, phases, paint, distractors, per-frame jitter", lo=0)


@dataclass(frozen=True)
class SimMirrorConfig:
    """Where the rendered camera's mirror really is in its frames (the simulated camera's own truth;
    camera.calibration is what the robot believes, and calibrate or perception.mirror may correct it)."""

    cx: float = _f(360.0, "the mirror centre in the rendered frame, x (px, continuous coordinates); "
                          "camera.sim.effects.mirror_offset_px moves it", lo=0.0, hi=4096.0)
    cy: float = _f(288.0, "the mirror centre in the rendered frame, y (px)", lo=0.0, hi=4096.0)
    r_in: float = _f(36.0, "inner radius of the rendered mirror annulus (px)", lo=0.0, hi=2048.0)
    r_out: float = _f(250.0, "outer radius of the rendered mirror annulus (px)", lo=1.0, hi=2048.0)


@dataclass(frozen=True)
class SimCameraConfig:
    """The rendered omnidirectional camera (docs/simulated-world.md, set A)."""

    xi: float = _f(0.86, "unified projection mirror parameter", lo=0.0, hi=1.0)
    f_px: float = _f(142.0, "unified projection focal parameter (px)", lo=10.0, hi=2000.0)
    viewpoint_m: float = _f(0.465, "height of the single viewpoint above the floor", lo=0.31, hi=3.0)
    chassis_r_m: float = _f(0.18, "radius of the chassis disc that hides the floor", lo=0.0, hi=1.0)
    chassis_z_m: float = _f(0.237, "height of the chassis disc", lo=0.0, hi=1.0)
    noise_sd: float = _f(3.0, "sensor noise, grey levels (s.d.)", lo=0.0, hi=50.0)
    blur_sigma: float = _f(0.6, "optical blur (Gaussian sigma, px)", lo=0.0, hi=5.0)
    light_jitter: float = _f(0.04, "relative brightness change between frames (s.d.)", lo=0.0, hi=0.5)
    seed: int = _f(0, "seed of the camera's noise", lo=0)
    room_size_m: tuple[float, float] = _f((10.0, 10.0), "rendered lab, width (x) and depth (y)")
    room_center_m: tuple[float, float] = _f((0.0, 1.5), "centre of the rendered lab in the world frame (x, y)")
    wall_height_m: float = _f(2.5, "height of the lab's walls (the ceiling above is plain)", lo=0.5, hi=10.0)
    texture_seed: int = _f(1, "seed of the floor and wall textures (the lab's look, not per-frame noise)", lo=0)
    mirror: SimMirrorConfig = _fd(SimMirrorConfig, "where the rendered camera's mirror really is (camera.calibration "
                                                   "is the robot's belief)")
    profile: str = _f("lab", "lab: as rough as the paper's lab camera (camera.sim.effects, docs/simulated-world.md "
                             "Sect. 12); clean: exact geometry (data/config-clean.yaml)", choices=("clean", "lab"))
    effects: SimCameraEffectsConfig = _fd(SimCameraEffectsConfig, "the lab effects, each null = the profile's value")


@dataclass(frozen=True)
class CameraConfig:
    """The frame source (robot/camera.py)."""

    source: str = _f("sim", "sim, a capture device (0, /dev/video0), an image, a folder of images or a video file")
    width: int = _f(720, "frame width (PAL)", lo=16, hi=4096)
    height: int = _f(576, "frame height (PAL)", lo=16, hi=4096)
    read_timeout_s: float = _f(2.0, "a source that gives no new frame for this long is an error", lo=0.05, hi=60.0)
    calibration: CalibrationConfig = _fd(CalibrationConfig, "mirror position in the raw frame")
    sim: SimCameraConfig = _fd(SimCameraConfig, "the rendered camera")


def _default_colors():
    return {"red": ((0, 8), (172, 180)), "yellow": ((20, 35),), "green": ((45, 85),)}


@dataclass(frozen=True)
class PerceptionConfig:
    """Unfolding and segmentation (paper Sect. 2.2.1)."""

    pan_w: int = _f(1571, "panorama width iw (paper Sect. 2.2.1)", lo=16, hi=8192)
    pan_h: int = _f(214, "panorama height ih (paper Sect. 2.2.1)", lo=8, hi=2048)
    denoise_ksize: int = _f(3, "median filter size for slight denoising (1 = off)", lo=1, hi=9)
    interpolation: str = _f("nearest", "unfolding sampler: nearest raw pixel or linear (bilinear)",
                            choices=("linear", "nearest"))
    saturation_min: int = _f(110, "minimum HSV saturation of an obstacle pixel (0-255)", lo=0, hi=255)
    value_min: int = _f(50, "minimum HSV value of an obstacle pixel (0-255)", lo=0, hi=255)
    colors: dict = _fd(_default_colors, "obstacle colours: name -> list of OpenCV hue ranges [lo, hi] (0-180)")
    hue_margin: int = _f(4, "every colour's hue ranges widened by this many hue units at both ends (paint that "
                            "varies from obstacle to obstacle)", lo=0, hi=30)
    saturation_gap_min: int = _f(80, "a pixel of an obstacle colour's hue with saturation from this up to "
                                     "saturation_min joins where it fills a row gap of at most gap_fill_cols between "
                                     "that colour's pixels (a highlight washing the paint out); 0: off", lo=0,
                                 hi=255)
    gap_fill_cols: int = _f(15, "the widest row gap washed-out pixels fill (saturation_gap_min), columns", lo=0,
                            hi=200)
    morph_ksize: int = _f(3, "light morphological clean-up kernel (1 = off)", lo=1, hi=15)
    horizon_row: int = _f(85, "a segment's top row must be at or below this row (below the horizon)", lo=0,
                          hi=2048)
    min_fill: float = _f(0.4, "minimum fill ratio, coloured pixels / bounding box (paper: 0.4)", lo=0.0, hi=1.0)
    min_area: int = _f(150, "minimum segment area in px (paper: 150)", lo=1, hi=100000)
    min_area_hidden: int = _f(60, "a smaller segment of at least this many px is kept when a nearer obstacle of "
                                  "another colour stands beside it, hiding the rest (pta/segment.py); 0 = off "
                                  "(the paper's filter)", lo=0, hi=100000)
    split_merged: bool = _f(True, "separate obstacles of one colour merged in one segment (pta/split.py), by steps "
                                  "of its bottom edge and by a width beyond what its rows allow (false: the paper's "
                                  "segments)")
    split_step_rows: float = _f(3.0, "split: a jump of the bottom edge of at least this many rows between adjacent "
                                     "columns cuts a segment", lo=0.5, hi=100.0)
    split_step_frac: float = _f(0.08, "split: ... and of at least this fraction of the segment's height", lo=0.0,
                                hi=1.0)
    split_min_cols: int = _f(5, "split: no part narrower than this many columns is split off", lo=2, hi=200)
    split_width_ratio: float = _f(1.2, "split: a part wider than this times the width w-hat its rows imply holds "
                                       "another obstacle", lo=1.0, hi=10.0)
    split_level_rows: float = _f(0.5, "split: a column is at a part's top or bottom level within this many rows",
                                 lo=0.0, hi=20.0)
    split_rear_top_rows: float | None = _f(2.5, "split: a part whose bottom steps up from its neighbour's but whose "
                                                 "top is level with the neighbour's and more than this many rows below "
                                                 "the top its own bottom implies is the neighbour's edge and joins it "
                                                 "(pta/split.py, join_edges); null: off", lo=0.0, hi=100.0)
    shape_max_range_m: float | None = _f(5.0, "place: a segment's bottom row must reach the floor contact of an "
                                              "obstacle this far away, m (a poster on a wall and what lies beyond "
                                              "do not; pta/shape.py); null: no limit", lo=0.5, hi=100.0)
    shape_flat_ratio: float = _f(0.4, "flat: a segment must be at least this fraction as high as an obstacle whose "
                                      "top row is its own (a rug is not; pta/shape.py); 0: off", lo=0.0, hi=1.0)
    merge_pieces_gap: float = _f(0.15, "pieces of one colour at most this fraction of one obstacle's width apart "
                                       "(2 columns at least) are joined when their edges run on across the gap and "
                                       "together they are one obstacle wide (a highlight cut them; pta/shape.py); "
                                       "0: never", lo=0.0, hi=1.0)
    shape_tall_ratio: float = _f(1.35, "tall: a segment (as the split leaves it) must not be more than this times as "
                                       "high as an obstacle whose foot is its bottom row (a poster is; pta/shape.py); "
                                       "0: off", lo=0.0, hi=10.0)
    shape_near_ratio: float = _f(0.6, "near: a segment whose top row is that of an obstacle too near the robot for "
                                      "another to stand in front of it (world.robot_radius_m + 1.5 "
                                      "world.obstacle_diameter_m) must be at least this fraction as wide as an "
                                      "obstacle whose top row is its own (a rug is not; pta/shape.py); 0: off",
                                 lo=0.0, hi=1.0)
    split_bottom_width: bool = _f(True, "split: one obstacle's width is the larger of w-hat and the width its bottom "
                                        "row implies (pta/shape.py), so a tall obstacle is not cut by the width sign")
    mirror_find: str = _f("track", "the mirror centre the panorama is unfolded about: off = camera.calibration's; "
                                   "start = found in the first frame (robot calibrate's finder); track = found "
                                   "there, then the mirror's rim refitted every mirror_track_frames frames, smoothed",
                          choices=("off", "start", "track"))
    tilt_find: str = _f("start", "the camera tilt the panorama is corrected for: off = camera.calibration's "
                                 "tilt_deg / tilt_toward_deg; start = found in the first frame from the chassis "
                                 "edge (robot calibrate's measure; calibration's where no edge is found)",
                        choices=("off", "start"))
    mirror_track_frames: int = _f(10, "mirror_find track: refit the mirror's rim every this many frames", lo=1,
                                  hi=100000)
    mirror_warn_px: float = _f(2.0, "mirror_find: warn (one line) when the centre found is this far from "
                                    "camera.calibration's, px", lo=0.0, hi=1000.0)
    mirror_max_px: float = _f(15.0, "mirror_find: a centre found farther than this from camera.calibration's is not "
                                    "used (a warning says so; run robot calibrate), px", lo=0.0, hi=1000.0)


@dataclass(frozen=True)
class CorrectionConfig:
    """Correction of the initial sensory state (paper Sect. 2.2.2): its coefficients, a camera calibration."""

    model: str = _f("models/correction.yaml", "correction-model file (relative to the project root; robot/"
                                              "modelfiles/correction.py): correction.yaml is what make models fitted "
                                              "on our (lab) camera, clean/correction.yaml on the clean one, "
                                              "correction-paper.yaml the paper's (fitted on its camera)")
    occlusion_touch_px: float | None = _f(3.0, "partly hidden segments: one whose side a nearer segment (larger top "
                                               "row) on that side ends within this many columns of, or reaches "
                                               "into, and that is narrower than "
                                               "w-hat(y, h) is cut by it: its width is w-hat alone and its free side "
                                               "stays (null: the paper's average w~ = (w + w-hat) / 2 for every "
                                               "segment)", lo=0.0, hi=100.0)
    merged_ratio: float | None = _f(1.25, "merged segments: one wider than this times w-hat(y, h) is two obstacles "
                                          "of one colour overlapping in view: its width is w-hat alone (null: the "
                                          "paper's average)", lo=1.0, hi=10.0)


@dataclass(frozen=True)
class ForwardConfig:
    """Visual and tactile forward models (paper Sect. 3.2)."""

    model: str = _f("models/fm.yaml", "visual FM model file (relative to the project root): fm.yaml is what "
                                      "make models chose by the 50-step and range tests (clean/fm.yaml on the clean "
                                      "camera and robot), fm-paper.yaml the paper's")
    correction_step: bool | None = _f(None, "correction step in long-term simulation (paper Sect. 3.2): null = as "
                                            "the model file says (make models measured it: off for fm.yaml, where it "
                                            "raised the 50-step errors; on in fm-paper.yaml), true/false overrides")
    w_from_y: tuple[float, float] = _f((3.68, -318.2), "w-hat' = a y-hat + b in the correction step")
    y_from_w: tuple[float, float] = _f((0.265, 87.0), "y-hat_corr = a w-hat_corr + b in the correction step "
                                                      "(paper Eq. 1)")
    tactile_w: float | None = _f(None, "tactile FM: a collision when any predicted w exceeds this (px); null = the "
                                       "FM file's tactile.w (make models derives it from tactile_clearance_m through "
                                       "the camera geometry); 215 = the paper's (its camera at 0.30 m)", lo=1.0,
                                 hi=2000.0)
    tactile_clearance_m: float = _f(0.35, "make models: the imagined robot's clearance radius, m; the tactile "
                                          "threshold is the width of an obstacle whose centre is this plus the "
                                          "obstacle radius away. 0.35 = half of world.passage_disc_m, so the "
                                          "imagined robot passes where the ground truth's disc passes (paper: "
                                          "0.30, its bumper ring)", lo=0.01, hi=5.0)


@dataclass(frozen=True)
class CollectFmConfig:
    """The forward-model training collection, ``collect-fm`` (paper Sect. 3.2.1; robot/collect/fm.py)."""

    set_ups: str = _f("data/arrangements/fm", "folder of set-up YAML files, used in sorted order and cycled "
                                              "(relative to the project root)")
    sequences: int = _f(120, "random motor sequences to record (paper: 120)", lo=1, hi=99999)
    steps_min: int = _f(45, "shortest sequence, moves (drawn uniformly; paper: 55 on average)", lo=1, hi=10000)
    steps_max: int = _f(65, "longest sequence, moves", lo=1, hi=10000)
    p_forward: float = _f(0.5, "probability of drawing F; L and R share the rest (paper: ca. 6300 F, 3100 L, "
                               "3600 R)", lo=0.0, hi=1.0)
    near_w_px: float = _f(185.0, "F is replaced by a turn when an obstacle ahead is wider than this (px; 187 px "
                                 "is 0.55 m centre to centre on the rendered camera): keeps the real body clear "
                                 "during the walk; not forward.tactile_w, which is derived from the FM this "
                                 "collection trains", lo=0.0, hi=2000.0)
    ahead_deg: float = _f(90.0, "'ahead' for that check: within this angle of straight ahead (the body, 0.25 m "
                                "radius, can graze a close obstacle up to ~75 deg aside)", lo=0.0, hi=180.0)
    empty_steps: int = _f(3, "end a sequence after this many perceptions in a row without an obstacle", lo=1,
                          hi=10000)
    time_scale: float = _f(20.0, "sim.time_scale of a collection in the simulated world (collect-fm --time-scale)",
                           lo=0.1, hi=100.0)


@dataclass(frozen=True)
class CollectImConfig:
    """The inverse-model training collection, ``collect-im`` (paper Sect. 3.3.2; robot/collect/im.py)."""

    set_ups: str = _f("data/arrangements/im", "folder of set-up YAML files (paper: 6 arrangements of about 10 "
                                              "obstacles), used in sorted order (relative to the project root)")
    headings: int = _f(8, "viewing directions per set-up: the start heading turned in 360/headings deg steps "
                          "(paper: 8)", lo=1, hi=360)
    start_fraction: float = _f(1.0, "where the robot stands: this fraction of the way from the set-up's start "
                                    "position to the centroid of its obstacles (1 = the centroid)", lo=0.0, hi=1.0)
    steps: int = _f(100, "real moves per start, a search before each (paper: 100)", lo=1, hi=10000)
    p_forward: float = _f(0.5, "random move: probability of F; L and R share the rest", lo=0.0, hi=1.0)
    ring_margin_px: float = _f(35.0, "back off at the bumper ring: no F while an obstacle ahead is wider than "
                                     "the tactile threshold minus this (151 px, about 0.68 m, with the FM file's "
                                     "186.3 px; 180 px with the paper's 215; one step near contact adds 20-30 px)", lo=0.0, hi=1000.0)
    ahead_deg: float = _f(90.0, "'ahead' for backing off: within this angle of straight ahead", lo=0.0, hi=180.0)
    seek_w_px: float = _f(200.0, "bias towards obstacles: while no obstacle is wider than this (about 0.52 m "
                                 "away), the move heads for the widest one with probability p_seek (above the "
                                 "back-off width: it keeps the robot facing obstacles at the ring)", lo=0.0,
                          hi=2000.0)
    p_seek: float = _f(0.35, "probability of heading for the widest obstacle when none is that near (else a "
                             "random move)", lo=0.0, hi=1.0)
    depth: int = _f(7, "short-term search: moves per simulated sequence (paper: 7)", lo=1, hi=12)
    cost_forward: float = _f(0.0, "short-term search: cost of F (paper: 0)", lo=0.0, hi=1e6)
    cost_rotation: float = _f(20.0, "short-term search: cost of L or R (paper: 20)", lo=0.0, hi=1e6)
    cost_switch: float = _f(10.0, "short-term search: switching between translation and rotation (paper: 10)",
                            lo=0.0, hi=1e6)
    cost_reversal: float = _f(1000.0, "short-term search: switching between the rotations (paper: 1000)",
                              lo=0.0, hi=1e6)
    tie_break: str = _f("clearance", "short-term search: of equally cheap sequences take the one farthest from "
                                     "the obstacles (clearance: least sum of the nearest obstacle's w over its "
                                     "states) or the first in letter order F < L < R (prefix); pta/search.py",
                        choices=("clearance", "prefix"))
    time_scale: float = _f(20.0, "sim.time_scale of a collection in the simulated world (collect-im --time-scale)",
                           lo=0.1, hi=100.0)


@dataclass(frozen=True)
class InverseConfig:
    """The inverse model (paper Sect. 3.3): its file, its blob image, its training (tools/im/train_im.py)."""

    model: str = _f("models/im.npz", "IM file (relative to the project root), with its YAML sidecar models/im.yaml "
                                     "(clean/im.npz: the clean camera's)")
    strict_tactile: bool = _f(False, "refuse an IM trained for another forward.tactile_w (false: warn)")
    blob_h_of_w: tuple[float, float, float] = _f(
        (-2.239, 0.6501, -0.001803), "blob circle centre row: h-hat(w) = a + b w + c w^2 px, a camera calibration "
        "(pta/blob.py: 2000 obstacles rendered by robot/sim/omnicam.py, d 0.42-4 m, seed 0, rms 0.98 px)")
    blob_radius_scale: float = _f(1.0, "blob circle diameter / segment width scaled to the blob image",
                                  lo=0.05, hi=4.0)
    max_components: int = _f(20, "PLS components tried per module by cross-validation", lo=1, hi=200)
    components: str = _f("min-mse", "components per module from the grouped CV: min-mse (least CV error) or "
                                     "one-se (smallest k within one standard error of it); chosen by grouped CV of "
                                     "IM-DET on the training set (data/arrangements/im, 5 folds by arrangement): "
                                     "min-mse 7/7/7 agreed 87.9 %, one-se 4/4/4 85.8 % (letter-order labels)",
                         choices=("min-mse", "one-se"))
    targets: str = _f("labels", "module targets: labels (the paper's: the search's label, its tie-break "
                                "included) or ties (0.5 where both moves of a module are equally cheap optimal first "
                                "moves; needs an IM dataset of format 2); by the same CV labels agreed 87.9 % with the "
                                "labels and 91.1 % with any optimal move, ties 85.6 % and 92.3 % (letter-order labels)",
                      choices=("labels", "ties"))
    cv_folds: int = _f(5, "cross-validation folds (grouped by arrangement, else by start)", lo=2, hi=50)
    test_fraction: float = _f(0.25, "fraction of arrangements held out for the accuracy report", lo=0.0, hi=0.9)
    augment_mirror: bool = _f(True, "training also on each training example's mirror image (x -> -x), labelled by "
                                    "the dataset's own search (tools/im/augment.py; held-out IM-DET agreement 88.6 "
                                    "-> 89.7 %)")
    augment_turns: int = _f(1, "training also on this many copies of every training example (and mirror image) "
                               "turned in place by a random angle within +-augment_turn_deg, labelled by the search "
                               "(with the mirror images: 1 copy 90.4 %, 2 copies 90.3 %)", lo=0, hi=10)
    augment_turn_deg: float = _f(7.5, "largest turn of those copies, deg (half the robot's 15 deg turn)",
                                 lo=0.0, hi=180.0)


@dataclass(frozen=True)
class SupervisorConfig:
    """The supervisor, ``run`` (robot/supervisor/): the state machine's knobs, acting, recording."""

    act: str = _f("drive", "what the robot does with an affordance: drive (corridor: follow the successful "
                           "trial; dead end: turn away) or none (perceive and classify only)", choices=("none", "drive"))
    cycles: int = _f(30, "capture-perceive-simulate-act cycles of a run (run --cycles; 0 = until stopped, the "
                         "service's setting)", lo=0, hi=100000000)
    steps_per_cycle: int = _f(5, "moves of the successful trial executed before re-perceiving and re-simulating "
                                 "(so forward-model errors do not accumulate)", lo=1, hi=1000)
    turn_away_deg: float = _f(180.0, "dead end: turn away by about this much (executed turns of simulate's "
                                     "dead-reckoned turn), then report", lo=0.0, hi=720.0)
    stop_when_clear: bool = _f(True, "a finite run ends when no obstacle is perceived within clear_ahead_deg of "
                                     "straight ahead (the arrangement is behind the robot)")
    clear_ahead_deg: float = _f(100.0, "'ahead' for stop_when_clear, deg either side of straight ahead", lo=0.0,
                                hi=180.0)
    low_battery_v: float | None = _f(None, "a battery at or below this many volts stops the robot before its next "
                                           "cycle: it says so in STATUS= and waits (WAITING) until the battery is "
                                           "0.2 V above it (null: the robot's own LowBattery from its CONFIG packet, "
                                           "else 11.0)", lo=0.0, hi=30.0)
    idle_s: float = _f(1.0, "an endless run (cycles 0) with no obstacle ahead does not drive: it waits this long "
                            "and looks again (the camera sees only the obstacles, not the lab's walls)", lo=0.0, hi=600.0)
    runs_per_cycle: int = _f(5, "independent simulation runs per cycle from the same perceived state (robot/"
                                "supervisor/policy.py; each run up to simulate.max_trials trials)", lo=1, hi=1000)
    entrance_runs: int | None = _f(None, "simulation runs of an entrance decision (null: runs_per_cycle); inside "
                                         "and after a turn away, runs_per_cycle", lo=1, hi=1000)
    corridor_runs: int = _f(1, "a cycle's affordance is corridor when at least this many of its runs found a way on "
                               "(a met trial that does not end behind the entrance; at most runs_per_cycle)",
                            lo=1, hi=1000)
    min_headway_m: float = _f(0.0, "a met trial is a way on when its dead-reckoned end lies at least this far ahead "
                                   "of the entrance, along the heading the robot had there (the supervisor's own "
                                   "check, on top of the simulate section's criterion)", lo=-100.0, hi=100.0)
    mouth_m: float = _f(1.0, "the mouth's half-width: a met trial that ends behind the entrance line is still a way "
                             "on when its path keeps this far from the entrance point (out through a side gap; the "
                             "way back out of the mouth passes closer). The generated arrangements' mouth "
                             "obstacles stand 0.6-1.15 m from the start", lo=0.0, hi=100.0)
    dead_end_cycles: int = _f(3, "once the robot has entered (a corridor at the entrance), it turns away only after "
                                 "this many dead-end cycles in a row; until then it drives the best way on or "
                                 "collision-free prefix", lo=1, hi=1000)
    entrance_frame: str = _f("mouth", "the entrance frame of the supervisor's checks (robot/supervisor/policy.py): mouth (the "
                                      "arrangement's, from the mouth perceived at the entrance: the widest gap in bearing "
                                      "between two obstacles) or start (the robot's pose at the entrance)",
                             choices=("mouth", "start"))
    approach_mouth_m: float | None = _f(0.6, "a robot that perceives itself more than this before the mouth line "
                                              "(entrance_frame mouth) first drives to the mouth's midpoint, facing "
                                              "along its axis, and decides there: the paper classifies from the "
                                              "entrance, m (null: it decides where it stands)", lo=0.0, hi=100.0)
    remember_exits: bool = _f(True, "once in, remember the ends of ways on as exits (entrance frame); a blind cycle heads "
                                    "for the nearest open one and the robot turns away only when none is open")
    exit_merge_m: float = _f(0.5, "a way on ending within this of a remembered exit is that exit, m", lo=0.0, hi=10.0)
    exit_closed_m: float = _f(0.45, "a remembered exit is shown closed when a perceived obstacle's centre stands within "
                                    "this of it, m", lo=0.0, hi=10.0)
    exit_reached_m: float = _f(0.3, "a remembered exit is reached when the robot is within this of it, m", lo=0.0, hi=10.0)
    exit_stall_cycles: int = _f(3, "a remembered exit is given up after this many blind cycles in a row in which "
                                   "nothing (no trial's collision-free prefix, not the straight way the FM "
                                   "predicts free) brings the robot 5 cm closer to it", lo=1, hi=1000)
    exit_max_blind_cycles: int = _f(8, "... or after this many blind cycles headed for it in all", lo=1, hi=1000)
    schedule_inside: bool = _f(False, "keep simulate.partial_schedule after entering (false: once the robot has "
                                      "entered, every PARTIAL restart draws; the schedule is chosen for the view "
                                      "from the entrance, and inside a cycle's runs must differ to find a way on)")
    drop_after_move: int = _f(0, "frames always dropped after a move (a capture card's buffer depth; 0 for the "
                                 "simulated camera)", lo=0, hi=100)
    fresh_frame_tries: int = _f(5, "after a move, frames grabbed at most until one is newer than the end of the "
                                   "motion (then a camera fault)", lo=1, hi=1000)
    fault_backoff_initial_s: float = _f(0.5, "first wait before retrying the failing part after a fault",
                                        lo=0.0, hi=600.0)
    fault_backoff_max_s: float = _f(10.0, "longest wait between retries (the back-off doubles up to it)",
                                    lo=0.0, hi=3600.0)
    max_faults: int = _f(0, "give up (exit 1, systemd restarts) after this many faults in a row (0 = never)",
                         lo=0, hi=1000000)
    reconnect_wait_s: float = _f(5.0, "CONNECTING: wait this long for the driver's link to come up before "
                                      "counting a fault", lo=0.1, hi=600.0)
    record: bool = _f(False, "record each cycle's raw frame, odometry, segments, decision and executed moves "
                             "as MCAP under the data folder, record/rec-NNNNNN.mcap (make run: on)")
    record_max_mb: float = _f(500.0, "recordings are rotated under this cap: a new file at a tenth of it (at most "
                                     "100 MB), the oldest whole files deleted once the record folder would hold "
                                     "more, MB", lo=0.1, hi=1e6)
    record_still_s: float = _f(10.0, "a frame with no move before or after it (the robot standing: a wait, "
                                     "act none) is recorded at most this often, s; its cycle's segments and "
                                     "decision always are; frames before and after a move always are "
                                     "(0: every standing frame the writer keeps up with)", lo=0.0, hi=1e6)
    data_dir: str = _f("runs", "data folder when run has no --out and systemd gives no $STATE_DIRECTORY "
                               "(relative to the working directory)")
    sim_link: str = _f("pty", "how run reaches a sim:// robot: pty = the simulated Pioneer on a real "
                              "pseudo-terminal through pyserial and the driver, inprocess = the sim:// URL",
                       choices=("pty", "inprocess"))
    sim_time_scale: float = _f(4.0, "sim.time_scale of a run in the simulated world", lo=0.1, hi=100.0)
    birdseye_px_per_m: float = _f(120.0, "scale of the run's bird's-eye picture", lo=10.0, hi=2000.0)


def simulate_section(table=SIMULATE_SETTINGS) -> type:
    """The ``simulate`` section's dataclass: ``condition``, then one field per setting of the
    table (:data:`pta.simulate_settings.SETTINGS`: type, default, range, doc), then the
    experiment's own settings (which do not reach the criterion)."""
    own_first = [("condition", str, _f("DET/FORWARD-CONTINUE/PARTIAL", "task condition IM/ANTI-OSCILLATION/RESTART "
                                       "(paper Sect. 4.1): IM DET, PROB, RANDOM; NONE, CONTINUE, FORWARD, "
                                       "FORWARD-CONTINUE; FULL, PARTIAL"))]
    from_table = [(st.key, st.type, _f(st.default, st.doc, lo=st.lo, hi=st.hi, choices=st.choices))
                  for st in table]
    own_last = [
        ("fast", bool, _f(True, "run the compiled twin (pta/simulate_fast.py, identical runs) instead of the scalar "
                                "reference")),
        ("seed", int, _f(0, "seed of the simulation runs (and of the experiment's frames)", lo=0)),
        ("arrangements", str, _f("data/arrangements/experiment", "the experiment's arrangements (relative to the "
                                                                 "project root; paper Sect. 4.2: 60)")),
        ("repetitions", int, _f(10, "experiment: runs per arrangement and condition, each from its own rendered "
                                    "frame (paper Sect. 4.2: 10)", lo=1, hi=10000)),
        ("frames", str, _f("per_repetition", "experiment: render and perceive each arrangement's start frame once per "
                                             "repetition (its own camera noise) or once for all repetitions",
                           choices=("per_repetition", "once"))),
        ("jobs", int, _f(-1, "experiment: joblib n_jobs (-1: all cores)", lo=-64, hi=1024)),
    ]
    cls = dataclasses.make_dataclass("SimulateConfig", own_first + from_table + own_last, frozen=True)
    cls.__module__, cls.__qualname__ = __name__, "SimulateConfig"
    cls.__doc__ = ("Long-term internal simulation and the experiment (paper Sects. 3.4, 4; robot/simulation.py); "
                   "the criterion's and the limits' keys from pta/simulate_settings.py.")
    return cls


SimulateConfig = simulate_section()


@dataclass(frozen=True)
class LiveViewConfig:
    """The live view (robot/liveview): a read-only web page of what the robot perceives and imagines."""

    enabled: bool = _f(False, "serve the live view while the supervisor runs (run --liveview; off on the robot "
                              "by default, on for make run)")
    host: str = _f("127.0.0.1", "address to bind; anything but 127.0.0.1 / ::1 / localhost needs liveview.token")
    port: int = _f(8102, "TCP port (run --liveview-port; 0: any free port; the address is printed before the "
                         "first cycle)", lo=0, hi=65535)
    token: str = _f("", "shared secret for clients other than 127.0.0.1 / ::1 and for the e-stop "
                        "(header X-Liveview-Token or ?token=); empty: loopback only, no e-stop")
    max_fps: float = _f(2.0, "pictures rendered per second at most (in the live view's own thread)",
                        lo=0.1, hi=30.0)
    idle_s: float = _f(5.0, "no picture is rendered when no request came for this long, s", lo=0.5, hi=3600.0)
    jpeg_quality: int = _f(80, "JPEG quality of the raw frame and the panorama", lo=10, hi=100)
    birdseye_px: int = _f(480, "side of the bird's-eye picture, px", lo=120, hi=2000)
    birdseye_m: float = _f(4.0, "side of the square the bird's-eye picture shows, m", lo=0.5, hi=50.0)
    keep_serving_s: float = _f(0.0, "after a finite run ends, keep serving its last cycle this long, s "
                                    "(run --keep-serving; 0: stop with the run; Ctrl-C or SIGTERM ends it sooner)",
                               lo=0.0, hi=1e7)


@dataclass(frozen=True)
class Config:
    """The whole of config.yaml."""

    robot: RobotConfig = _fd(RobotConfig, "the P2OS link")
    sim: SimRobotConfig = _fd(SimRobotConfig, "the simulated Pioneer")
    world: WorldConfig = _fd(WorldConfig, "the simulated world")
    camera: CameraConfig = _fd(CameraConfig, "the camera")
    perception: PerceptionConfig = _fd(PerceptionConfig, "unfolding and segmentation")
    correction: CorrectionConfig = _fd(CorrectionConfig, "correction of sensory states")
    forward: ForwardConfig = _fd(ForwardConfig, "forward models")
    collect_fm: CollectFmConfig = _fd(CollectFmConfig, "forward-model training collection")
    collect_im: CollectImConfig = _fd(CollectImConfig, "inverse-model training collection")
    im: InverseConfig = _fd(InverseConfig, "inverse model")
    supervisor: SupervisorConfig = _fd(SupervisorConfig, "the supervisor (run)")
    simulate: SimulateConfig = _fd(SimulateConfig, "internal simulation and the experiment")
    liveview: LiveViewConfig = _fd(LiveViewConfig, "the live view (web page)")


# --------------------------------------------------------------------------- loading
def _type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp))


def _convert(value: Any, tp: Any, where: str, meta: dict) -> Any:
    """Check ``value`` against the annotation ``tp`` and the field's range; return the typed value."""
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a mapping (section), got {value!r}")
        return _build(tp, value, where)
    if origin in (Union, types.UnionType):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        return _convert(value, inner[0], where, meta)
    if tp is dict or origin is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a mapping, got {value!r}")
        return {str(k): _freeze(v) for k, v in value.items()}
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{where}: expected a list, got {value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(v, args[0], f"{where}[{i}]", {}) for i, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(f"{where}: expected {len(args)} numbers, got {value!r}")
        return tuple(_convert(v, a, f"{where}[{i}]", {}) for i, (v, a) in enumerate(zip(value, args)))
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: expected true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: expected an integer, got {value!r}")
    elif tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}: expected a number, got {value!r}")
        value = float(value)
        if value != value or value in (float("inf"), float("-inf")):
            raise ConfigError(f"{where}: expected a finite number, got {value!r}")
    elif tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected a string, got {value!r}")
    else:  # pragma: no cover - a programming error in this file
        raise TypeError(f"unsupported config type {_type_name(tp)} at {where}")
    lo, hi, choices = meta.get("lo"), meta.get("hi"), meta.get("choices")
    if choices is not None and value not in choices:
        raise ConfigError(f"{where}: {value!r} is not one of {', '.join(map(str, choices))}")
    if lo is not None and value < lo:
        raise ConfigError(f"{where}: {value!r} is below the minimum {lo}")
    if hi is not None and value > hi:
        raise ConfigError(f"{where}: {value!r} is above the maximum {hi}")
    return value


def _freeze(v: Any) -> Any:
    if isinstance(v, list):
        return tuple(_freeze(x) for x in v)
    if isinstance(v, dict):
        return {k: _freeze(x) for k, x in v.items()}
    return v


def _build(cls, data: dict, where: str):
    hints = typing.get_type_hints(cls)
    known = {f.name: f for f in dataclasses.fields(cls)}
    kwargs = {}
    for key, value in data.items():
        path = f"{where}.{key}" if where else str(key)
        if key not in known:
            raise ConfigError(f"{path}: unknown key (known: {', '.join(known)})")
        kwargs[key] = _convert(value, hints[key], path, dict(known[key].metadata))
    return cls(**kwargs)


def from_dict(data: dict | None, source: str = "<config>") -> Config:
    """Validate a plain mapping (as ``yaml.safe_load`` gives it) into a :class:`Config`."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the top level must be a mapping of sections, got {type(data).__name__}")
    try:
        cfg = _build(Config, data, "")
    except ConfigError as err:
        raise ConfigError(f"{source}: {err}") from err
    _cross_check(cfg, source)
    return cfg


def _cross_check(cfg: Config, source: str) -> None:
    from pta.simulate import Condition, Limits

    try:
        Condition.parse(cfg.simulate.condition)
    except ValueError as err:
        raise ConfigError(f"{source}: simulate.condition: {err}") from err
    sim = cfg.simulate
    try:                                                 # the rule is Limits'; the message names both keys
        Limits(partial_rotations=(sim.partial_rotations_min, sim.partial_rotations_max))
    except ValueError as err:
        raise ConfigError(f"{source}: simulate.partial_rotations_min: {sim.partial_rotations_min} is more than "
                          f"simulate.partial_rotations_max: {sim.partial_rotations_max}") from err
    for i, stage in enumerate(sim.partial_schedule):     # the rule is Limits'; the message names the stage
        try:
            Limits(partial_schedule=(stage,))
        except ValueError as err:
            raise ConfigError(f"{source}: simulate.partial_schedule[{i}]: {list(stage)} is not a branch fraction "
                              f"in [0, 1] and at least 1 rotation") from err
    if cfg.simulate.jobs == 0:
        raise ConfigError(f"{source}: simulate.jobs: 0 is not a number of jobs (-1: all cores, n > 0: n)")
    for key, cal in (("camera.calibration", cfg.camera.calibration), ("camera.sim.mirror", cfg.camera.sim.mirror)):
        if cal.r_in >= cal.r_out:
            raise ConfigError(f"{source}: {key}.r_in: {cal.r_in} must be below r_out {cal.r_out}")
    if cfg.robot.reconnect_initial_s > cfg.robot.reconnect_max_s:
        raise ConfigError(f"{source}: robot.reconnect_initial_s: {cfg.robot.reconnect_initial_s} "
                          f"is above reconnect_max_s {cfg.robot.reconnect_max_s}")
    sup = cfg.supervisor
    if sup.corridor_runs > sup.runs_per_cycle:
        raise ConfigError(f"{source}: supervisor.corridor_runs: {sup.corridor_runs} is above runs_per_cycle "
                          f"{sup.runs_per_cycle}")
    if sup.fault_backoff_initial_s > sup.fault_backoff_max_s:
        raise ConfigError(f"{source}: supervisor.fault_backoff_initial_s: {sup.fault_backoff_initial_s} "
                          f"is above fault_backoff_max_s {sup.fault_backoff_max_s}")
    for name, ranges in cfg.perception.colors.items():
        ok = isinstance(ranges, tuple) and len(ranges) > 0 and all(
            isinstance(r, tuple) and len(r) == 2 and all(isinstance(v, int) and not isinstance(v, bool)
                                                         and 0 <= v <= 180 for v in r) and r[0] <= r[1]
            for r in ranges)
        if not ok:
            raise ConfigError(f"{source}: perception.colors.{name}: {ranges!r} is not a list of "
                              f"[lo, hi] hue ranges within 0-180")


def load_config(path: str | Path | None = None, overrides: dict | None = None,
                names: dict[str, str] | None = None) -> Config:
    """Read, validate and freeze a config file (``config.yaml`` at the project root by default).

    ``overrides`` is a nested mapping merged over the file's content (used by commands whose
    flags replace config values, e.g. ``{"collect_fm": {"steps_min": 3}}``); each value is
    checked as a file's value would be (type, range, choices), and a bad one raises the same
    one-line ConfigError, naming what ``names`` maps its dotted key to (e.g.
    ``{"collect_fm.steps_min": "--steps-min"}``), else ``override collect_fm.steps_min``.
    """
    path = Path(path) if path is not None else DEFAULT_CONFIG
    data = read_yaml(path, "config file", ConfigError)
    if overrides:
        _check_overrides(Config, overrides, "", names or {})
        data = _merge(data if isinstance(data, dict) else {}, overrides)
    return from_dict(data, str(path))


def with_overrides(cfg: Config, overrides: dict, names: dict[str, str] | None = None) -> Config:
    """``cfg`` with the nested mapping ``overrides`` applied, checked as :func:`load_config` checks them."""
    _check_overrides(Config, overrides, "", names or {})

    def apply(obj, over: dict):
        changes = {k: apply(getattr(obj, k), v) if dataclasses.is_dataclass(getattr(obj, k)) else
                   _convert(v, typing.get_type_hints(type(obj))[k], k, {}) for k, v in over.items()}
        return dataclasses.replace(obj, **changes)

    out = apply(cfg, overrides)
    _cross_check(out, "overrides")
    return out


def _check_overrides(cls, over: dict, where: str, names: dict[str, str]) -> None:
    """Check each value of the nested mapping ``over`` against the field of section ``cls`` it replaces."""
    if not isinstance(over, dict):
        raise ConfigError(f"override {where}: expected a mapping (section), got {over!r}")
    hints = typing.get_type_hints(cls)
    known = {f.name: f for f in dataclasses.fields(cls)}
    for key, value in over.items():
        path = f"{where}.{key}" if where else str(key)
        if key not in known:
            raise ConfigError(f"override {path}: unknown key (known: {', '.join(known)})")
        if dataclasses.is_dataclass(hints[key]):
            _check_overrides(hints[key], value, path, names)
        else:
            _convert(value, hints[key], names.get(path, f"override {path}"), dict(known[key].metadata))


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


def project_path(p: str | Path) -> Path:
    """A path from the config, relative to the project root unless absolute."""
    p = Path(p)
    return p if p.is_absolute() else DEFAULT_CONFIG.parent / p


def dump_defaults() -> str:
    """The default config as commented YAML (used to write and to check config.yaml)."""
    lines: list[str] = []

    def emit(cls, indent: int):
        for f in dataclasses.fields(cls):
            hint = typing.get_type_hints(cls)[f.name]
            pad = "  " * indent
            doc = f.metadata.get("doc", "")
            if dataclasses.is_dataclass(hint):
                lines.append(f"{pad}{f.name}:{'' if indent else ''}  # {doc}")
                emit(hint, indent + 1)
                continue
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            lines.append(f"{pad}{f.name}: {_yaml_scalar(default)}  # {doc}")

    emit(Config, 0)
    return "\n".join(lines) + "\n"


def _yaml_scalar(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_yaml_scalar(x)}" for k, x in v.items()) + "}"
    if isinstance(v, tuple):
        return "[" + ", ".join(_yaml_scalar(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return yaml.safe_dump(v, default_style='"').strip() if v == "" or ":" in v or v != v.strip() else v
    return repr(v)
