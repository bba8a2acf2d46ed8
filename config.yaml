# pta-robot configuration: every parameter with its default: the paper's value where it belongs
# to the method, ours where we depart from it (docs/method.md), and our camera's and robot's
# calibrations as make models fitted them. The paper's profile: data/config-paper.yaml.
# Validated at start-up (robot/config.py): an unknown key, a wrong type or an
# out-of-range value stops every command with one line naming this file and the key.
# Regenerate after adding a key: python -m tools.write_config
robot:  # the P2OS link
  port: "sim://"  # pyserial URL: /dev/ttyUSB0, socket://host:8101, or sim:// (in-process simulator)
  baud: 9600  # serial speed of the HOST port (ignored for sockets)
  sync_tries: 3  # SYNC0/1/2 attempts per step before giving up
  sync_timeout_s: 1.0  # wait for each SYNC echo
  send_config: true  # request the CONFIG packet after OPEN (optional on a real robot)
  keepalive_s: 0.5  # send a command at least this often while connected
  link_timeout_s: 2.0  # no SIP for this long means the link is lost
  reconnect_initial_s: 0.5  # first back-off before reconnecting after link loss
  reconnect_max_s: 8.0  # longest back-off between reconnection attempts
  time_scale: 1.0  # the robot's clock runs this many times faster than the wall: 1 for a real robot; a simulated Pioneer behind a pty or socket run faster (make soak): the driver's keep-alive and timeouts are divided by it (robot/sim/clock.py)
  trans_speed_mm_s: 300  # SETV: top speed of MOVE
  rot_speed_deg_s: 60  # SETRV: top turn rate of DHEAD
  move_tolerance_mm: 10.0  # a MOVE is done within this distance of its target
  turn_tolerance_deg: 2.0  # a DHEAD is done within this angle of its target
  stopped_cycles: 3  # SIP cycles the robot must be stopped for a motion to count as done
  motion_timeout_s: 10.0  # a motion not done after this long is stopped and raises
  step_mm: 100  # one forward movement (paper Sect. 2.1: ca. 10 cm)
  turn_deg: 15  # one rotation (paper Sect. 2.1: ca. 15 degrees)
sim:  # the simulated Pioneer
  name: pta-sim  # robot name sent in the SYNC2 reply
  subtype: p3dx-sh  # robot subtype sent in the SYNC2 reply
  sip_cycle_s: 0.1  # SIP period once OPEN
  watchdog_s: 2.0  # motion stops after this long without a command (real ARCOS)
  battery_v: 13.0  # battery voltage reported in SIPs
  trans_vel_max_mm_s: 400  # top translational speed until SETV says otherwise
  trans_accel_mm_s2: 300  # translational acceleration and deceleration
  rot_vel_max_deg_s: 100  # top rotational speed until SETRV says otherwise
  rot_accel_deg_s2: 100  # rotational acceleration and deceleration
  e_stop_decel_mm_s2: 2000  # deceleration of E_STOP
  forward_fraction: 0.77  # true forward distance / odometry distance (docs/simulated-world.md Sect. 8)
  turn_fraction: 0.9133  # true turn / odometry turn (paper Sect. 3.2.1: 13.7 of 15 degrees)
  forward_noise: 0.03  # relative s.d. of the true forward distance per step
  turn_noise: 0.03  # relative s.d. of the true turn per step
  faults: ""  # fault injection spec, e.g. 'garbage=0.01,checksum=0.01,drop=0.05' (see robot/sim/faults.py)
  seed: 0  # seed of the simulator's noise and faults
  time_scale: 1.0  # simulated seconds per wall-clock second; > 1 runs the in-process simulated robot faster than real time (robot/sim/clock.py)
  profile: lab  # lab: wheel slip and bias as well as forward_noise and turn_noise (sim.effects); clean: forward_noise and turn_noise alone (data/config-clean.yaml)
  effects:  # the motion effects, each null = the profile's value
    slip_prob: null  # wheel slip: probability that a motion slips
    slip_sd: null  # wheel slip: relative s.d. of a slip's extra error
    forward_bias: null  # relative bias of the executed forward distance
    turn_bias: null  # relative bias of the executed turn
world:  # the simulated world
  arrangement: data/arrangements/experiment/corridor-01.yaml  # arrangement the simulated robot starts in (relative to the project root)
  obstacle_diameter_m: 0.4  # obstacle cylinder diameter (paper Sect. 2.1)
  obstacle_height_m: 0.3  # obstacle cylinder height (paper Sect. 2.1)
  robot_radius_m: 0.25  # Pioneer body radius for collisions
  passage_disc_m: 0.7  # disc that must fit through a gap for 'corridor' (docs/design.md, Files)
camera:  # the camera
  source: sim  # sim, a capture device (0, /dev/video0), an image, a folder of images or a video file
  width: 720  # frame width (PAL)
  height: 576  # frame height (PAL)
  read_timeout_s: 2.0  # a source that gives no new frame for this long is an error
  calibration:  # mirror position in the raw frame
    cx: 361.3  # raw image centre, x (px, continuous coordinates): python -m robot calibrate's on the default (lab) camera, 3 px off the mirror's nominal 360.0
    cy: 285.3  # raw image centre, y (px): calibrate's (nominal 288.0)
    r_in: 36.0  # inner radius of the mirror annulus (px)
    r_out: 250.0  # outer radius of the mirror annulus (px)
    forward_deg: 0.0  # direction of the robot's forward in the raw image, clockwise from up
    left_on_right: true  # mirror orientation: the robot's left appears on the raw image's right
    tilt_deg: 0.44  # the camera's tilt off vertical, degrees: python -m robot calibrate's on the default (lab) camera; the panorama is unfolded as an upright camera's, through camera.sim's projection (xi, f_px); 0 = upright
    tilt_toward_deg: 7.0  # the image direction the camera leans towards, degrees clockwise from up (calibrate's)
  sim:  # the rendered camera
    xi: 0.86  # unified projection mirror parameter
    f_px: 142.0  # unified projection focal parameter (px)
    viewpoint_m: 0.465  # height of the single viewpoint above the floor
    chassis_r_m: 0.18  # radius of the chassis disc that hides the floor
    chassis_z_m: 0.237  # height of the chassis disc
    noise_sd: 3.0  # sensor noise, grey levels (s.d.)
    blur_sigma: 0.6  # optical blur (Gaussian sigma, px)
    light_jitter: 0.04  # relative brightness change between frames (s.d.)
    seed: 0  # seed of the camera's noise
    room_size_m: [10.0, 10.0]  # rendered lab, width (x) and depth (y)
    room_center_m: [0.0, 1.5]  # centre of the rendered lab in the world frame (x, y)
    wall_height_m: 2.5  # height of the lab's walls (the ceiling above is plain)
    texture_seed: 1  # seed of the floor and wall textures (the lab's look, not per-frame noise)
    mirror:  # where the rendered camera's mirror really is (camera.calibration is the robot's belief)
      cx: 360.0  # the mirror centre in the rendered frame, x (px, continuous coordinates); camera.sim.effects.mirror_offset_px moves it
      cy: 288.0  # the mirror centre in the rendered frame, y (px)
      r_in: 36.0  # inner radius of the rendered mirror annulus (px)
      r_out: 250.0  # outer radius of the rendered mirror annulus (px)
    profile: lab  # lab: as rough as the paper's lab camera (camera.sim.effects, docs/simulated-world.md Sect. 12); clean: exact geometry (data/config-clean.yaml)
    effects:  # the lab effects, each null = the profile's value
      interlace_px: null  # PAL interlacing: s.d. of the odd field's horizontal offset per frame, px
      chroma: null  # chroma subsampling of the capture (through YCrCb)
      vignette: null  # vignetting: relative brightness lost at the mirror's rim (falls as r^2)
      light_field: null  # uneven light: amplitude of the room's smooth gain field
      light_drift: null  # light through the day: amplitude of the room light's slow change (period day_frames)
      shading: null  # extra Lambert contrast of the cylinders (normal vs light direction)
      highlight: null  # specular highlight on the cylinders, fraction of white
      floor_shadow: null  # darkening at the centre of an obstacle's soft floor shadow
      hue_sd_deg: null  # per-obstacle s.d. of the paint's hue, degrees of 360
      sat_sd: null  # per-obstacle relative s.d. of the paint's saturation
      size_sd: null  # per-obstacle relative s.d. of the drawn radius (drawing only: contact uses world.obstacle_diameter_m)
      height_sd: null  # per-obstacle relative s.d. of the drawn height
      tilt_deg: null  # the camera's tilt off vertical, degrees (its direction from the seed)
      mirror_offset_px: null  # the mirror centre's offset in the frame from camera.sim.mirror's (and so from the default camera.calibration), px (its direction from the seed)
      distractors: null  # floor patches and low wall posters in the obstacles' hues
      day_frames: 3000  # frames in one simulated day: the period of light_drift
      seed: 0  # seed of the effects' draws: directions, phases, paint, distractors, per-frame jitter
perception:  # unfolding and segmentation
  pan_w: 1571  # panorama width iw (paper Sect. 2.2.1)
  pan_h: 214  # panorama height ih (paper Sect. 2.2.1)
  denoise_ksize: 3  # median filter size for slight denoising (1 = off)
  interpolation: nearest  # unfolding sampler: nearest raw pixel or linear (bilinear)
  saturation_min: 110  # minimum HSV saturation of an obstacle pixel (0-255)
  value_min: 50  # minimum HSV value of an obstacle pixel (0-255)
  colors: {red: [[0, 8], [172, 180]], yellow: [[20, 35]], green: [[45, 85]]}  # obstacle colours: name -> list of OpenCV hue ranges [lo, hi] (0-180)
  hue_margin: 4  # every colour's hue ranges widened by this many hue units at both ends (paint that varies from obstacle to obstacle)
  saturation_gap_min: 80  # a pixel of an obstacle colour's hue with saturation from this up to saturation_min joins where it fills a row gap of at most gap_fill_cols between that colour's pixels (a highlight washing the paint out); 0: off
  gap_fill_cols: 15  # the widest row gap washed-out pixels fill (saturation_gap_min), columns
  morph_ksize: 3  # light morphological clean-up kernel (1 = off)
  horizon_row: 85  # a segment's top row must be at or below this row (below the horizon)
  min_fill: 0.4  # minimum fill ratio, coloured pixels / bounding box (paper: 0.4)
  min_area: 150  # minimum segment area in px (paper: 150)
  min_area_hidden: 60  # a smaller segment of at least this many px is kept when a nearer obstacle of another colour stands beside it, hiding the rest (pta/segment.py); 0 = off (the paper's filter)
  split_merged: true  # separate obstacles of one colour merged in one segment (pta/split.py), by steps of its bottom edge and by a width beyond what its rows allow (false: the paper's segments)
  split_step_rows: 3.0  # split: a jump of the bottom edge of at least this many rows between adjacent columns cuts a segment
  split_step_frac: 0.08  # split: ... and of at least this fraction of the segment's height
  split_min_cols: 5  # split: no part narrower than this many columns is split off
  split_width_ratio: 1.2  # split: a part wider than this times the width w-hat its rows imply holds another obstacle
  split_level_rows: 0.5  # split: a column is at a part's top or bottom level within this many rows
  split_rear_top_rows: 2.5  # split: a part whose bottom steps up from its neighbour's but whose top is level with the neighbour's and more than this many rows below the top its own bottom implies is the neighbour's edge and joins it (pta/split.py, join_edges); null: off
  shape_max_range_m: 5.0  # place: a segment's bottom row must reach the floor contact of an obstacle this far away, m (a poster on a wall and what lies beyond do not; pta/shape.py); null: no limit
  shape_flat_ratio: 0.4  # flat: a segment must be at least this fraction as high as an obstacle whose top row is its own (a rug is not; pta/shape.py); 0: off
  merge_pieces_gap: 0.15  # pieces of one colour at most this fraction of one obstacle's width apart (2 columns at least) are joined when their edges run on across the gap and together they are one obstacle wide (a highlight cut them; pta/shape.py); 0: never
  shape_tall_ratio: 1.35  # tall: a segment (as the split leaves it) must not be more than this times as high as an obstacle whose foot is its bottom row (a poster is; pta/shape.py); 0: off
  shape_near_ratio: 0.6  # near: a segment whose top row is that of an obstacle too near the robot for another to stand in front of it (world.robot_radius_m + 1.5 world.obstacle_diameter_m) must be at least this fraction as wide as an obstacle whose top row is its own (a rug is not; pta/shape.py); 0: off
  split_bottom_width: true  # split: one obstacle's width is the larger of w-hat and the width its bottom row implies (pta/shape.py), so a tall obstacle is not cut by the width sign
  mirror_find: track  # the mirror centre the panorama is unfolded about: off = camera.calibration's; start = found in the first frame (robot calibrate's finder); track = found there, then the mirror's rim refitted every mirror_track_frames frames, smoothed
  tilt_find: start  # the camera tilt the panorama is corrected for: off = camera.calibration's tilt_deg / tilt_toward_deg; start = found in the first frame from the chassis edge (robot calibrate's measure; calibration's where no edge is found)
  mirror_track_frames: 10  # mirror_find track: refit the mirror's rim every this many frames
  mirror_warn_px: 2.0  # mirror_find: warn (one line) when the centre found is this far from camera.calibration's, px
  mirror_max_px: 15.0  # mirror_find: a centre found farther than this from camera.calibration's is not used (a warning says so; run robot calibrate), px
correction:  # correction of sensory states
  model: models/correction.yaml  # correction-model file (relative to the project root; robot/modelfiles/correction.py): correction.yaml is what make models fitted on our (lab) camera, clean/correction.yaml on the clean one, correction-paper.yaml the paper's (fitted on its camera)
  occlusion_touch_px: 3.0  # partly hidden segments: one whose side a nearer segment (larger top row) on that side ends within this many columns of, or reaches into, and that is narrower than w-hat(y, h) is cut by it: its width is w-hat alone and its free side stays (null: the paper's average w~ = (w + w-hat) / 2 for every segment)
  merged_ratio: 1.25  # merged segments: one wider than this times w-hat(y, h) is two obstacles of one colour overlapping in view: its width is w-hat alone (null: the paper's average)
forward:  # forward models
  model: models/fm.yaml  # visual FM model file (relative to the project root): fm.yaml is what make models chose by the 50-step and range tests (clean/fm.yaml on the clean camera and robot), fm-paper.yaml the paper's
  correction_step: null  # correction step in long-term simulation (paper Sect. 3.2): null = as the model file says (make models measured it: off for fm.yaml, where it raised the 50-step errors; on in fm-paper.yaml), true/false overrides
  w_from_y: [3.68, -318.2]  # w-hat' = a y-hat + b in the correction step
  y_from_w: [0.265, 87.0]  # y-hat_corr = a w-hat_corr + b in the correction step (paper Eq. 1)
  tactile_w: null  # tactile FM: a collision when any predicted w exceeds this (px); null = the FM file's tactile.w (make models derives it from tactile_clearance_m through the camera geometry); 215 = the paper's (its camera at 0.30 m)
  tactile_clearance_m: 0.35  # make models: the imagined robot's clearance radius, m; the tactile threshold is the width of an obstacle whose centre is this plus the obstacle radius away. 0.35 = half of world.passage_disc_m, so the imagined robot passes where the ground truth's disc passes (paper: 0.30, its bumper ring)
collect_fm:  # forward-model training collection
  set_ups: data/arrangements/fm  # folder of set-up YAML files, used in sorted order and cycled (relative to the project root)
  sequences: 120  # random motor sequences to record (paper: 120)
  steps_min: 45  # shortest sequence, moves (drawn uniformly; paper: 55 on average)
  steps_max: 65  # longest sequence, moves
  p_forward: 0.5  # probability of drawing F; L and R share the rest (paper: ca. 6300 F, 3100 L, 3600 R)
  near_w_px: 185.0  # F is replaced by a turn when an obstacle ahead is wider than this (px; 187 px is 0.55 m centre to centre on the rendered camera): keeps the real body clear during the walk; not forward.tactile_w, which is derived from the FM this collection trains
  ahead_deg: 90.0  # 'ahead' for that check: within this angle of straight ahead (the body, 0.25 m radius, can graze a close obstacle up to ~75 deg aside)
  empty_steps: 3  # end a sequence after this many perceptions in a row without an obstacle
  time_scale: 20.0  # sim.time_scale of a collection in the simulated world (collect-fm --time-scale)
collect_im:  # inverse-model training collection
  set_ups: data/arrangements/im  # folder of set-up YAML files (paper: 6 arrangements of about 10 obstacles), used in sorted order (relative to the project root)
  headings: 8  # viewing directions per set-up: the start heading turned in 360/headings deg steps (paper: 8)
  start_fraction: 1.0  # where the robot stands: this fraction of the way from the set-up's start position to the centroid of its obstacles (1 = the centroid)
  steps: 100  # real moves per start, a search before each (paper: 100)
  p_forward: 0.5  # random move: probability of F; L and R share the rest
  ring_margin_px: 35.0  # back off at the bumper ring: no F while an obstacle ahead is wider than the tactile threshold minus this (151 px, about 0.68 m, with the FM file's 186.3 px; 180 px with the paper's 215; one step near contact adds 20-30 px)
  ahead_deg: 90.0  # 'ahead' for backing off: within this angle of straight ahead
  seek_w_px: 200.0  # bias towards obstacles: while no obstacle is wider than this (about 0.52 m away), the move heads for the widest one with probability p_seek (above the back-off width: it keeps the robot facing obstacles at the ring)
  p_seek: 0.35  # probability of heading for the widest obstacle when none is that near (else a random move)
  depth: 7  # short-term search: moves per simulated sequence (paper: 7)
  cost_forward: 0.0  # short-term search: cost of F (paper: 0)
  cost_rotation: 20.0  # short-term search: cost of L or R (paper: 20)
  cost_switch: 10.0  # short-term search: switching between translation and rotation (paper: 10)
  cost_reversal: 1000.0  # short-term search: switching between the rotations (paper: 1000)
  tie_break: clearance  # short-term search: of equally cheap sequences take the one farthest from the obstacles (clearance: least sum of the nearest obstacle's w over its states) or the first in letter order F < L < R (prefix); pta/search.py
  time_scale: 20.0  # sim.time_scale of a collection in the simulated world (collect-im --time-scale)
im:  # inverse model
  model: models/im.npz  # IM file (relative to the project root), with its YAML sidecar models/im.yaml (clean/im.npz: the clean camera's)
  strict_tactile: false  # refuse an IM trained for another forward.tactile_w (false: warn)
  blob_h_of_w: [-2.239, 0.6501, -0.001803]  # blob circle centre row: h-hat(w) = a + b w + c w^2 px, a camera calibration (pta/blob.py: 2000 obstacles rendered by robot/sim/omnicam.py, d 0.42-4 m, seed 0, rms 0.98 px)
  blob_radius_scale: 1.0  # blob circle diameter / segment width scaled to the blob image
  max_components: 20  # PLS components tried per module by cross-validation
  components: min-mse  # components per module from the grouped CV: min-mse (least CV error) or one-se (smallest k within one standard error of it); chosen by grouped CV of IM-DET on the training set (data/arrangements/im, 5 folds by arrangement): min-mse 7/7/7 agreed 87.9 %, one-se 4/4/4 85.8 % (letter-order labels)
  targets: labels  # module targets: labels (the paper's: the search's label, its tie-break included) or ties (0.5 where both moves of a module are equally cheap optimal first moves; needs an IM dataset of format 2); by the same CV labels agreed 87.9 % with the labels and 91.1 % with any optimal move, ties 85.6 % and 92.3 % (letter-order labels)
  cv_folds: 5  # cross-validation folds (grouped by arrangement, else by start)
  test_fraction: 0.25  # fraction of arrangements held out for the accuracy report
  augment_mirror: true  # training also on each training example's mirror image (x -> -x), labelled by the dataset's own search (tools/im/augment.py; held-out IM-DET agreement 88.6 -> 89.7 %)
  augment_turns: 1  # training also on this many copies of every training example (and mirror image) turned in place by a random angle within +-augment_turn_deg, labelled by the search (with the mirror images: 1 copy 90.4 %, 2 copies 90.3 %)
  augment_turn_deg: 7.5  # largest turn of those copies, deg (half the robot's 15 deg turn)
supervisor:  # the supervisor (run)
  act: drive  # what the robot does with an affordance: drive (corridor: follow the successful trial; dead end: turn away) or none (perceive and classify only)
  cycles: 30  # capture-perceive-simulate-act cycles of a run (run --cycles; 0 = until stopped, the service's setting)
  steps_per_cycle: 5  # moves of the successful trial executed before re-perceiving and re-simulating (so forward-model errors do not accumulate)
  turn_away_deg: 180.0  # dead end: turn away by about this much (executed turns of simulate's dead-reckoned turn), then report
  stop_when_clear: true  # a finite run ends when no obstacle is perceived within clear_ahead_deg of straight ahead (the arrangement is behind the robot)
  clear_ahead_deg: 100.0  # 'ahead' for stop_when_clear, deg either side of straight ahead
  low_battery_v: null  # a battery at or below this many volts stops the robot before its next cycle: it says so in STATUS= and waits (WAITING) until the battery is 0.2 V above it (null: the robot's own LowBattery from its CONFIG packet, else 11.0)
  idle_s: 1.0  # an endless run (cycles 0) with no obstacle ahead does not drive: it waits this long and looks again (the camera sees only the obstacles, not the lab's walls)
  runs_per_cycle: 5  # independent simulation runs per cycle from the same perceived state (robot/supervisor/policy.py; each run up to simulate.max_trials trials)
  entrance_runs: null  # simulation runs of an entrance decision (null: runs_per_cycle); inside and after a turn away, runs_per_cycle
  corridor_runs: 1  # a cycle's affordance is corridor when at least this many of its runs found a way on (a met trial that does not end behind the entrance; at most runs_per_cycle)
  min_headway_m: 0.0  # a met trial is a way on when its dead-reckoned end lies at least this far ahead of the entrance, along the heading the robot had there (the supervisor's own check, on top of the simulate section's criterion)
  mouth_m: 1.0  # the mouth's half-width: a met trial that ends behind the entrance line is still a way on when its path keeps this far from the entrance point (out through a side gap; the way back out of the mouth passes closer). The generated arrangements' mouth obstacles stand 0.6-1.15 m from the start
  dead_end_cycles: 3  # once the robot has entered (a corridor at the entrance), it turns away only after this many dead-end cycles in a row; until then it drives the best way on or collision-free prefix
  entrance_frame: mouth  # the entrance frame of the supervisor's checks (robot/supervisor/policy.py): mouth (the arrangement's, from the mouth perceived at the entrance: the widest gap in bearing between two obstacles) or start (the robot's pose at the entrance)
  approach_mouth_m: 0.6  # a robot that perceives itself more than this before the mouth line (entrance_frame mouth) first drives to the mouth's midpoint, facing along its axis, and decides there: the paper classifies from the entrance, m (null: it decides where it stands)
  remember_exits: true  # once in, remember the ends of ways on as exits (entrance frame); a blind cycle heads for the nearest open one and the robot turns away only when none is open
  exit_merge_m: 0.5  # a way on ending within this of a remembered exit is that exit, m
  exit_closed_m: 0.45  # a remembered exit is shown closed when a perceived obstacle's centre stands within this of it, m
  exit_reached_m: 0.3  # a remembered exit is reached when the robot is within this of it, m
  exit_stall_cycles: 3  # a remembered exit is given up after this many blind cycles in a row in which nothing (no trial's collision-free prefix, not the straight way the FM predicts free) brings the robot 5 cm closer to it
  exit_max_blind_cycles: 8  # ... or after this many blind cycles headed for it in all
  schedule_inside: false  # keep simulate.partial_schedule after entering (false: once the robot has entered, every PARTIAL restart draws; the schedule is chosen for the view from the entrance, and inside a cycle's runs must differ to find a way on)
  drop_after_move: 0  # frames always dropped after a move (a capture card's buffer depth; 0 for the simulated camera)
  fresh_frame_tries: 5  # after a move, frames grabbed at most until one is newer than the end of the motion (then a camera fault)
  fault_backoff_initial_s: 0.5  # first wait before retrying the failing part after a fault
  fault_backoff_max_s: 10.0  # longest wait between retries (the back-off doubles up to it)
  max_faults: 0  # give up (exit 1, systemd restarts) after this many faults in a row (0 = never)
  reconnect_wait_s: 5.0  # CONNECTING: wait this long for the driver's link to come up before counting a fault
  record: false  # record each cycle's raw frame, odometry, segments, decision and executed moves as MCAP under the data folder, record/rec-NNNNNN.mcap (make run: on)
  record_max_mb: 500.0  # recordings are rotated under this cap: a new file at a tenth of it (at most 100 MB), the oldest whole files deleted once the record folder would hold more, MB
  record_still_s: 10.0  # a frame with no move before or after it (the robot standing: a wait, act none) is recorded at most this often, s; its cycle's segments and decision always are; frames before and after a move always are (0: every standing frame the writer keeps up with)
  data_dir: runs  # data folder when run has no --out and systemd gives no $STATE_DIRECTORY (relative to the working directory)
  sim_link: pty  # how run reaches a sim:// robot: pty = the simulated Pioneer on a real pseudo-terminal through pyserial and the driver, inprocess = the sim:// URL
  sim_time_scale: 4.0  # sim.time_scale of a run in the simulated world
  birdseye_px_per_m: 120.0  # scale of the run's bird's-eye picture
simulate:  # internal simulation and the experiment
  condition: DET/FORWARD-CONTINUE/PARTIAL  # task condition IM/ANTI-OSCILLATION/RESTART (paper Sect. 4.1): IM DET, PROB, RANDOM; NONE, CONTINUE, FORWARD, FORWARD-CONTINUE; FULL, PARTIAL
  max_trials: 13  # simulation trials per run (paper Sect. 3.4: 30; 13: the first trial, up to 4 aimed restarts and the schedule's 8, after which drawn restarts found a passage in 0.2-0.5 % of corridors; docs/method.md)
  max_steps: 90  # moves a trial may take (paper Sect. 3.4: 60, the paper's criterion: surviving them is a corridor; with the through criterion the room to get past a deep arrangement)
  max_im_invocations: 300  # IM invocations after which a trial stops (paper Sect. 4.1.2: 300)
  collision_veto: true  # a forward move the FMs predict to collide is replaced by a turn (the last turn's direction, else the one the IM prefers) instead of ending the trial (false: the paper); pta/simulate.py, docs/method.md 'Collision veto'
  partial_from: first  # PARTIAL restart: branch from the run's first trial, whose prefix is the way in (previous: from the previous trial, the paper Sect. 4.1.3)
  partial_turns: alternate  # PARTIAL restart: direction of the rotations, drawn at the first restart and the other way at each later one (random: drawn at every restart, the paper)
  partial_rotations_min: 3  # PARTIAL restart: fewest rotations, drawn uniformly up to partial_rotations_max (paper Sect. 4.1.3: 3 and 3)
  partial_rotations_max: 7  # PARTIAL restart: most rotations (7 x 13.7 deg = 96 deg, about the right angle a side exit beside the entrance needs)
  partial_schedule: [[0.4, 6], [0.9, 6], [0.1, 6], [0.65, 6]]  # PARTIAL restart: [branch fraction 0-1 of the branch range, rotations] fixing the first restarts pair by pair (one to each side under alternate; 6 x 13.7 deg = 82 deg); the restarts after it draw ([]: every restart draws, the paper)
  partial_aim: 4  # PARTIAL restart: the first restarts, at most this many, one per opening, widest first, aim at the openings the perceived state shows (a gap of partial_aim_gap_m or more in the ring of obstacles, not the mouth): branch where the first trial's pose sees the opening nearest, turn toward it; partial_schedule and the drawn restarts follow (0: off; only with partial_from: first); pta.simulate.aim_restarts
  partial_aim_gap_m: 0.7  # PARTIAL restart: the least gap between obstacle surfaces, m, that partial_aim takes for an opening (0.70: the ground truth's passage disc)
  max_turns: 20  # corridor criterion: at most this many turns in a trial (paper Sect. 3.4: 20)
  max_turn_imbalance: 10  # corridor criterion: |left - right turns| at most this (paper Sect. 3.4: 10)
  max_w_px: null  # extra criterion, clearance: largest predicted w along the path, px (null: off)
  max_retreat_m: 0.1  # extra criterion: after a forward move, the dead-reckoned position along the initial heading at least -this, m (a way through does not go back out past the entrance, turned about or sideways; null: off)
  min_progress_m: 0.3  # extra criterion: dead-reckoned progress along the initial heading of a complete trial, m, at least this (null: off)
  progress_from: mouth  # extra criteria: progress (min_progress_m) is measured from the start along the initial heading (start), or from the perceived mouth, the line through the two obstacles either side of the widest gap in bearing, along its normal (mouth; retreat then along that normal too, from the line when the start is inside it); pta.simulate.perceived_mouth
  approach_mouth_m: 0.6  # a start more than this before the perceived mouth line, m, first imagines driving to the mouth's midpoint and facing along its axis, as the supervisor drives there before it decides (each move predicted by the FM and counted); the trials start there (null: off, the paper: trials start where the robot stands); pta.simulate.approach_of
  max_net_rotation_deg: null  # extra criterion: |net rotation| of a complete trial, deg, at most this (null: off)
  clear_ahead_deg: 75.0  # through criterion: a trial meets the corridor criterion once every predicted obstacle is more than this many deg from straight ahead (and the end criteria hold); one that only survives max_steps does not (null: off, the paper's rule)
  trials_to_agree: 1  # a run is a corridor when this many trials met the criterion (paper: 1)
  step_m: null  # dead reckoning: executed forward step, m (null: the FM file's forward.step_m)
  turn_deg: null  # dead reckoning: executed rotation, deg (null: from the FM file's left rotation dx / K, K = pan_w / 2 pi)
  fast: true  # run the compiled twin (pta/simulate_fast.py, identical runs) instead of the scalar reference
  seed: 0  # seed of the simulation runs (and of the experiment's frames)
  arrangements: data/arrangements/experiment  # the experiment's arrangements (relative to the project root; paper Sect. 4.2: 60)
  repetitions: 10  # experiment: runs per arrangement and condition, each from its own rendered frame (paper Sect. 4.2: 10)
  frames: per_repetition  # experiment: render and perceive each arrangement's start frame once per repetition (its own camera noise) or once for all repetitions
  jobs: -1  # experiment: joblib n_jobs (-1: all cores)
liveview:  # the live view (web page)
  enabled: false  # serve the live view while the supervisor runs (run --liveview; off on the robot by default, on for make run)
  host: 127.0.0.1  # address to bind; anything but 127.0.0.1 / ::1 / localhost needs liveview.token
  port: 8102  # TCP port (run --liveview-port; 0: any free port; the address is printed before the first cycle)
  token: ""  # shared secret for clients other than 127.0.0.1 / ::1 and for the e-stop (header X-Liveview-Token or ?token=); empty: loopback only, no e-stop
  max_fps: 2.0  # pictures rendered per second at most (in the live view's own thread)
  idle_s: 5.0  # no picture is rendered when no request came for this long, s
  jpeg_quality: 80  # JPEG quality of the raw frame and the panorama
  birdseye_px: 480  # side of the bird's-eye picture, px
  birdseye_m: 4.0  # side of the square the bird's-eye picture shows, m
  keep_serving_s: 0.0  # after a finite run ends, keep serving its last cycle this long, s (run --keep-serving; 0: stop with the run; Ctrl-C or SIGTERM ends it sooner)
