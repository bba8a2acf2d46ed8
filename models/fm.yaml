# The default visual FM, chosen by tools/make_models.py (make models): range-correct geometric model (pta/forward.py),
# correction step off (the only candidate that passes the range test).
kind: geometric
pan_w: 1571
forward:
  radius_m: 0.2
  step_m: 0.07344615646252114
  w_offset: -0.7158949288891376
  y_of_w: [88.01619548143466, 0.23860905964108894, 0.00018422438002660413]
rotation:
  left: [0.017486783245221633, 60.94164294428629, -0.0069133794225294835]
  right: [0.005146476642913698, -61.01722090261283, -0.009105304829770388]
correction_step: false
fit:
  n_forward: 4653
  n_left: 2459
  n_right: 2526
  r2_dw: 0.9105544941300997
  rms_dw: 1.2025614819853965
  r2_dx: 0.9879377158452397
  rms_dx: 1.0018160197422057
  r2_dy: 0.651749274532299
  rms_dy: 0.7096826334178167
  r2_y_of_w: 0.8598490544208819
  rms_y_of_w: 4.889549422710816
  n_segments: 9904
  left_sd: [1.2283502242488464, 3.751609428930526, 0.9029531038020119]
  right_sd: [1.2353549205841492, 3.7317516350278472, 1.200882259797329]
  rms_dw_dx: 1.1067496228522122
  fifty_step_mae_px:
    without_correction: {x: 14.2224, y: 1.7914, w: 2.6018, n: 117}
    with_correction: {x: 26.167, y: 5.0589, w: 17.411, n: 117}
  range_test:
    without_correction:
      2 m: {steps: 21, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 34, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 47, steps_real: 46, monotone: true, first_bad_step: null}
    with_correction:
      2 m: {steps: 20, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 31, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 38, steps_real: 46, monotone: false, first_bad_step: 1}
provenance:
  source: tools.make_models
  dataset: runs/models-0/fm
  seed: 0
  dataset_meta: {mode: collect-fm, world: simulated, seed: 0, set_ups: data/arrangements/fm, set_up_count: 120,
    steps_min: 45, steps_max: 65, p_forward: 0.5, near_w: 185.0, ahead_px: 392.75, empty_steps: 3, step_mm: 100,
    turn_deg: 15, segments: 'raw (w, h, x, y), no correction (paper Sect. 2.2.2)'}
  sequences: 120
  date: '2026-12-25T06:33:33+00:00'
  n_examples: 9638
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
      paperfit, correction off: {range_test_passed: false, relative_error: 1.8363}
      paperfit, correction on: {range_test_passed: false, relative_error: 2.9536}
      geometric, correction off: {range_test_passed: true, relative_error: 0.9308}
      geometric, correction on: {range_test_passed: false, relative_error: 2.8263}
tactile: {w: 185.3925, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: -0.7158949288891376,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
