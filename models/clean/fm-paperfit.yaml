# Visual FM, the paper's forms (Sect. 3.2.1), fitted by tools/make_models.py (make models);
# correction step off by the same tests.
kind: paper
pan_w: 1571
forward:
  dw: [0.003549285372394851, -0.3324453390023773]
  dx: [0.004330811510494081, -0.34336021856109133]
  dy: [0.0009276495893385791, -0.08633431389105134]
rotation:
  left: [-0.00282258064516129, 59.79173387096774, 0.0]
  right: [0.0027711797307996833, -59.80344418052257, 0.00870942201108472]
correction_step: false
fit:
  n_forward: 4665
  n_left: 2480
  n_right: 2526
  r2_dw: 0.9237172729406946
  rms_dw: 1.0934563597209122
  r2_dx: 0.9932177254677932
  rms_dx: 0.7640569156568042
  r2_dy: 0.806581342651464
  rms_dy: 0.49864918027467986
  left_sd: [0.8587735633090309, 1.8159997406959059, 0.4885792437459402]
  right_sd: [0.8729643443651243, 1.850687321298538, 0.49133762868977815]
  y_from_w: [0.2849451024656864, 85.94986200307284]
  w_from_y: [3.4915779181290527, -299.7988813500513]
  fifty_step_mae_px:
    without_correction: {x: 10.1859, y: 1.7579, w: 7.6605, n: 122}
    with_correction: {x: 22.2517, y: 4.9354, w: 16.9421, n: 122}
  range_test:
    without_correction:
      2 m: {steps: 20, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 34, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: null, steps_real: 46, monotone: false, first_bad_step: 1}
    with_correction:
      2 m: {steps: 21, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 30, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 41, steps_real: 46, monotone: false, first_bad_step: 1}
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
  model: paperfit
tactile: {w: 186.2597, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: 0.15126959215632668,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
