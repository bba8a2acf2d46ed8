# Visual FM, the paper's forms (Sect. 3.2.1), fitted by tools/make_models.py (make models);
# correction step off by the same tests.
kind: paper
pan_w: 1571
forward:
  dw: [0.0032086924238600902, -0.29998400908835215]
  dx: [0.003945597763355495, -0.30658319788540717]
  dy: [0.0008859232468843156, -0.08284483876708129]
rotation:
  left: [0.0028328611898017, 60.93140428976123, -0.014973694860380412]
  right: [-0.005108055009823182, -61.03516699410609, -0.0137524557956778]
correction_step: false
fit:
  n_forward: 4683
  n_left: 2471
  n_right: 2545
  r2_dw: 0.8282870055111011
  rms_dw: 1.6492788811070203
  r2_dx: 0.9636244929922658
  rms_dx: 1.7369767716035929
  r2_dy: 0.682123974358201
  rms_dy: 0.6851661036350195
  left_sd: [1.221515629458587, 3.750414682433427, 0.9777877004995076]
  right_sd: [1.2625688092723044, 3.7384584698057846, 1.1179054692291388]
  y_from_w: [0.2714704369866556, 87.34787470945311]
  w_from_y: [3.1429410630995127, -265.86464307355664]
  fifty_step_mae_px:
    without_correction: {x: 24.2009, y: 2.5162, w: 10.4541, n: 118}
    with_correction: {x: 29.503, y: 4.5792, w: 15.6543, n: 118}
  range_test:
    without_correction:
      2 m: {steps: 22, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 39, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: null, steps_real: 46, monotone: false, first_bad_step: 1}
    with_correction:
      2 m: {steps: 22, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 33, steps_real: 33, monotone: false, first_bad_step: 1}
      4 m: {steps: 44, steps_real: 46, monotone: false, first_bad_step: 1}
provenance:
  source: tools.make_models
  dataset: runs/models-0/fm
  seed: 0
  dataset_meta: {mode: collect-fm, world: simulated, seed: 0, set_ups: data/arrangements/fm, set_up_count: 120,
    steps_min: 45, steps_max: 65, p_forward: 0.5, near_w: 185.0, ahead_px: 392.75, empty_steps: 3, step_mm: 100,
    turn_deg: 15, segments: 'raw (w, h, x, y), no correction (paper Sect. 2.2.2)'}
  sequences: 120
  date: '2026-12-25T04:24:24+00:00'
  n_examples: 9699
  model: paperfit
tactile: {w: 185.3023, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: -0.8061036103248309,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
