# The default visual FM, chosen by tools/make_models.py (make models): range-correct geometric model (pta/forward.py),
# correction step off (the only candidate that passes the range test).
kind: geometric
pan_w: 1571
forward:
  radius_m: 0.2
  step_m: 0.0766443820229974
  w_offset: 0.15126959215632668
  y_of_w: [84.60629870626569, 0.32703247888367837, -0.00021374130746371067]
rotation:
  left: [-0.00282258064516129, 59.79173387096774, 0.0]
  right: [0.0027711797307996833, -59.80344418052257, 0.00870942201108472]
correction_step: false
fit:
  n_forward: 4665
  n_left: 2480
  n_right: 2526
  r2_dw: 0.9660761733454597
  rms_dw: 0.7291901060443133
  r2_dx: 0.9975957816104998
  rms_dx: 0.45490947835949547
  r2_dy: 0.8247738144260872
  rms_dy: 0.47461933978787907
  r2_y_of_w: 0.9964959645908188
  rms_y_of_w: 0.7315038559449775
  n_segments: 9859
  left_sd: [0.8587735633090309, 1.8159997406959059, 0.4885792437459402]
  right_sd: [0.8729643443651243, 1.850687321298538, 0.49133762868977815]
  rms_dw_dx: 0.6077256141772475
  fifty_step_mae_px:
    without_correction: {x: 6.4694, y: 0.6449, w: 1.4083, n: 122}
    with_correction: {x: 22.582, y: 4.9, w: 16.4816, n: 122}
  range_test:
    without_correction:
      2 m: {steps: 20, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 34, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 47, steps_real: 46, monotone: true, first_bad_step: null}
    with_correction:
      2 m: {steps: 20, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 29, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 36, steps_real: 46, monotone: false, first_bad_step: 1}
provenance:
  source: tools.make_models
  dataset: runs/models-0/fm
  seed: 0
  dataset_meta: {mode: collect-fm, world: simulated, seed: 0, set_ups: data/arrangements/fm, set_up_count: 120,
    steps_min: 45, steps_max: 65, p_forward: 0.5, near_w: 185.0, ahead_px: 392.75, empty_steps: 3, step_mm: 100,
    turn_deg: 15, segments: 'raw (w, h, x, y), no correction (paper Sect. 2.2.2)'}
  sequences: 120
  date: '2026-12-25T06:45:26+00:00'
  n_examples: 9671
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
      paperfit, correction off: {range_test_passed: false, relative_error: 1.1076}
      paperfit, correction on: {range_test_passed: false, relative_error: 2.6624}
      geometric, correction off: {range_test_passed: true, relative_error: 0.4008}
      geometric, correction on: {range_test_passed: false, relative_error: 2.6372}
tactile: {w: 186.2597, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: 0.15126959215632668,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
