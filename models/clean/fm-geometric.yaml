# Visual FM, range-correct geometric model (pta/forward.py), fitted by tools/make_models.py (make models);
# correction step off by the same tests.
kind: geometric
pan_w: 1571
forward:
  radius_m: 0.2
  step_m: 0.0766730776113531
  w_offset: 0.16718775692276827
  y_of_w: [84.57252313197277, 0.3281184473130702, -0.00021961785838964012]
rotation:
  left: [-0.002797761790567546, 59.78876898481215, -0.002797761790567546]
  right: [-0.0011741682974559687, -59.80254403131116, 0.010567514677103719]
correction_step: false
fit:
  n_forward: 4723
  n_left: 2502
  n_right: 2555
  r2_dw: 0.9660674805996519
  rms_dw: 0.7262587678353606
  r2_dx: 0.997586010773736
  rms_dx: 0.4538351761907101
  r2_dy: 0.8249869244189527
  rms_dy: 0.4716899279524762
  r2_y_of_w: 0.9987064490543017
  rms_y_of_w: 0.4438488920218517
  n_segments: 9965
  left_sd: [0.8568575158245685, 1.815051028263719, 0.48682909138178265]
  right_sd: [0.8693512612620766, 1.847739769526277, 0.4905026285475187]
  rms_dw_dx: 0.6055650935307405
  fifty_step_mae_px:
    without_correction: {x: 6.3706, y: 0.6329, w: 1.3928, n: 127}
    with_correction: {x: 22.8027, y: 4.9084, w: 16.4143, n: 127}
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
  date: '2026-12-13T09:18:37+00:00'
  n_examples: 9780
  model: geometric
tactile: {w: 186.2756, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: 0.16718775692276827,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
