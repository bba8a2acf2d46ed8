# Visual FM, the paper's forms (Sect. 3.2.1), fitted by tools/make_models.py (make models);
# correction step off by the same tests.
kind: paper
pan_w: 1571
forward:
  dw: [0.0035409498025906713, -0.33143797540927566]
  dx: [0.004337914604160679, -0.3442210725260826]
  dy: [0.0009247600562427711, -0.08600566441483734]
rotation:
  left: [-0.002797761790567546, 59.78876898481215, -0.002797761790567546]
  right: [-0.0011741682974559687, -59.80254403131116, 0.010567514677103719]
correction_step: false
fit:
  n_forward: 4723
  n_left: 2502
  n_right: 2555
  r2_dw: 0.9226639044709266
  rms_dw: 1.096413707451947
  r2_dx: 0.9931572222206562
  rms_dx: 0.7640938583825007
  r2_dy: 0.8064695047233725
  rms_dy: 0.4960164255617115
  left_sd: [0.8568575158245685, 1.815051028263719, 0.48682909138178265]
  right_sd: [0.8693512612620766, 1.847739769526277, 0.4905026285475187]
  y_from_w: [0.28502286810118055, 85.93718212076544]
  w_from_y: [3.4980121992388544, -300.4336276192286]
  fifty_step_mae_px:
    without_correction: {x: 10.497, y: 1.7612, w: 7.7435, n: 127}
    with_correction: {x: 22.7718, y: 4.9325, w: 16.8972, n: 127}
  range_test:
    without_correction:
      2 m: {steps: 20, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 34, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: null, steps_real: 46, monotone: false, first_bad_step: 1}
    with_correction:
      2 m: {steps: 21, steps_real: 20, monotone: true, first_bad_step: null}
      3 m: {steps: 30, steps_real: 33, monotone: true, first_bad_step: null}
      4 m: {steps: 40, steps_real: 46, monotone: false, first_bad_step: 1}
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
  model: paperfit
tactile: {w: 186.2756, clearance_m: 0.35, radius_m: 0.2, distance_m: 0.55, w_offset: 0.16718775692276827,
  pan_w: 1571, rule: 'w = w_offset + 2K asin(R / d), d = clearance_m + radius_m, K = pan_w / 2 pi (pta.geometry.width_at)',
  paper: '215 px: its camera at its 0.30 m bumper ring (Sect. 3.2.3); config forward.tactile_w: 215'}
