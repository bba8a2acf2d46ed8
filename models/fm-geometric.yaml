# Visual FM, range-correct geometric model (pta/forward.py), fitted by tools/make_models.py (make models);
# correction step off by the same tests.
kind: geometric
pan_w: 1571
forward:
  radius_m: 0.2
  step_m: 0.07325895676579768
  w_offset: -0.8618016837262674
  y_of_w: [89.10160315414429, 0.21716657095904338, 0.0002760112649415891]
rotation:
  left: [0.004024144869215292, 60.95774647887324, -0.011267605633802818]
  right: [0.0, -61.047955974842765, 0.025943396226415096]
correction_step: false
fit:
  n_forward: 4682
  n_left: 2485
  n_right: 2544
  r2_dw: 0.8947268484909093
  rms_dw: 1.303734191613324
  r2_dx: 0.9842141488308567
  rms_dx: 1.1409506413008752
  r2_dy: 0.6184575974575157
  rms_dy: 0.7435945837543961
  r2_y_of_w: 0.8378294533940062
  rms_y_of_w: 5.269792989133292
  n_segments: 9979
  left_sd: [1.3031396475692567, 3.851653771141573, 1.0488442440642607]
  right_sd: [1.3204963808446804, 3.717106753163534, 1.2451616638505691]
  rms_dw_dx: 1.2250492251878136
  fifty_step_mae_px:
    without_correction: {x: 13.7692, y: 2.3349, w: 2.6502, n: 120}
    with_correction: {x: 26.2035, y: 4.5993, w: 16.6362, n: 120}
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
  date: '2026-12-25T02:53:19+00:00'
  n_examples: 9711
  model: geometric
tactile: {w: 185.2466, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: -0.8618016837262674,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
