# Visual FM, the paper's forms (Sect. 3.2.1), fitted by tools/make_models.py (make models);
# correction step off by the same tests.
kind: paper
pan_w: 1571
forward:
  dw: [0.003247516262484248, -0.30268586417524673]
  dx: [0.003947941385405009, -0.3060931068748899]
  dy: [0.0008496638322335241, -0.07869032067120477]
rotation:
  left: [0.017486783245221633, 60.94164294428629, -0.0069133794225294835]
  right: [0.005146476642913698, -61.01722090261283, -0.009105304829770388]
correction_step: false
fit:
  n_forward: 4653
  n_left: 2459
  n_right: 2526
  r2_dw: 0.8305183645430622
  rms_dw: 1.6553481587055132
  r2_dx: 0.9656422416948198
  rms_dx: 1.6907741707776907
  r2_dy: 0.6647600189058347
  rms_dy: 0.6962994732264053
  left_sd: [1.2283502242488464, 3.751609428930526, 0.9029531038020119]
  right_sd: [1.2353549205841492, 3.7317516350278472, 1.200882259797329]
  y_from_w: [0.2748681963560983, 86.87105531403706]
  w_from_y: [3.124058714588937, -263.01170703246595]
  fifty_step_mae_px:
    without_correction: {x: 23.3091, y: 2.1928, w: 12.2063, n: 117}
    with_correction: {x: 29.6616, y: 5.1844, w: 17.452, n: 117}
  range_test:
    without_correction:
      2 m: {steps: 21, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 35, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 83, steps_real: 46, monotone: false, first_bad_step: 1}
    with_correction:
      2 m: {steps: 22, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 31, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 40, steps_real: 46, monotone: false, first_bad_step: 1}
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
  model: paperfit
tactile: {w: 185.3925, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: -0.7158949288891376,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
