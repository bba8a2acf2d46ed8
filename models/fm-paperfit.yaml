# Visual FM, the paper's forms (Sect. 3.2.1), fitted by tools/make_models.py (make models);
# correction step off by the same tests.
kind: paper
pan_w: 1571
forward:
  dw: [0.0032602656225889414, -0.3049785116484917]
  dx: [0.003925632458607928, -0.3047934064237185]
  dy: [0.0008438202717467729, -0.07852823167549214]
rotation:
  left: [0.004024144869215292, 60.95774647887324, -0.011267605633802818]
  right: [0.0, -61.047955974842765, 0.025943396226415096]
correction_step: false
fit:
  n_forward: 4682
  n_left: 2485
  n_right: 2544
  r2_dw: 0.8155771504655422
  rms_dw: 1.725589968088748
  r2_dx: 0.9622711109606584
  rms_dx: 1.7638833608658944
  r2_dy: 0.6368994555749086
  rms_dy: 0.7254011884466794
  left_sd: [1.3031396475692567, 3.851653771141573, 1.0488442440642607]
  right_sd: [1.3204963808446804, 3.717106753163534, 1.2451616638505691]
  y_from_w: [0.2714185019097366, 87.39686796508956]
  w_from_y: [3.077346132706625, -259.22582606852114]
  fifty_step_mae_px:
    without_correction: {x: 23.021, y: 2.1047, w: 11.0607, n: 120}
    with_correction: {x: 30.3671, y: 4.8234, w: 16.2517, n: 120}
  range_test:
    without_correction:
      2 m: {steps: 22, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 37, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: null, steps_real: 46, monotone: false, first_bad_step: 1}
    with_correction:
      2 m: {steps: 22, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 32, steps_real: 33, monotone: false, first_bad_step: 1}
      4 m: {steps: 43, steps_real: 46, monotone: false, first_bad_step: 1}
provenance:
  source: tools.make_models
  dataset: runs/models-0/fm
  seed: 0
  dataset_meta: {mode: collect-fm, world: simulated, seed: 0, set_ups: data/arrangements/fm, set_up_count: 120,
    steps_min: 45, steps_max: 65, p_forward: 0.5, near_w: 185.0, ahead_px: 392.75, empty_steps: 3, step_mm: 100,
    turn_deg: 15, segments: 'raw (w, h, x, y), no correction (paper Sect. 2.2.2)'}
  sequences: 120
  date: '2026-12-25T02:53:19+00:00'
  n_examples: 9711
  model: paperfit
tactile: {w: 185.2466, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: -0.8618016837262674,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
