# The default visual FM, chosen by tools/make_models.py (make models): range-correct geometric model (pta/forward.py),
# correction step off (the only candidate that passes the range test).
kind: geometric
pan_w: 1571
forward:
  radius_m: 0.2
  step_m: 0.07325023436586121
  w_offset: -0.8061036103248309
  y_of_w: [88.67800413589332, 0.22907381540255106, 0.00021599991873641478]
rotation:
  left: [0.0028328611898017, 60.93140428976123, -0.014973694860380412]
  right: [-0.005108055009823182, -61.03516699410609, -0.0137524557956778]
correction_step: false
fit:
  n_forward: 4683
  n_left: 2471
  n_right: 2545
  r2_dw: 0.9107467625354211
  rms_dw: 1.189062016027793
  r2_dx: 0.9881598560438629
  rms_dx: 0.9909870389505502
  r2_dy: 0.6742152677401293
  rms_dy: 0.6936371513849996
  r2_y_of_w: 0.8548195374483616
  rms_y_of_w: 4.937170599475005
  n_segments: 9971
  left_sd: [1.221515629458587, 3.750414682433427, 0.9777877004995076]
  right_sd: [1.2625688092723044, 3.7384584698057846, 1.1179054692291388]
  rms_dw_dx: 1.0945144561238236
  fifty_step_mae_px:
    without_correction: {x: 14.0128, y: 1.9755, w: 2.3711, n: 118}
    with_correction: {x: 25.4313, y: 4.4186, w: 15.7184, n: 118}
  range_test:
    without_correction:
      2 m: {steps: 21, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 34, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 47, steps_real: 46, monotone: true, first_bad_step: null}
    with_correction:
      2 m: {steps: 21, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 31, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 39, steps_real: 46, monotone: false, first_bad_step: 1}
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
  model: geometric
  choice:
    model: geometric
    file: fm-geometric.yaml
    correction_step: false
    reason: the only candidate that passes the range test
    rule: range test passed at every distance (monotone approach to contact, steps within the tolerance
      of the real robot's), then the lowest 50-step errors in x, y and w at once; failing that, the lowest
      x / 35.5 + y / 4.75 + w / 17.0
    range_tolerance: 0.15
    range_min_steps: 2
    candidates:
      paperfit, correction off: {range_test_passed: false, relative_error: 1.8264}
      paperfit, correction on: {range_test_passed: false, relative_error: 2.7159}
      geometric, correction off: {range_test_passed: true, relative_error: 0.9501}
      geometric, correction on: {range_test_passed: false, relative_error: 2.5712}
tactile: {w: 185.3023, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: -0.8061036103248309,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
