# The paper's visual forward model (Schenck, Hasenbein, Moeller, Sect. 3.2.1).
# Written by hand from the paper, not by make models; format: robot/modelfiles/fm.py.
kind: paper
pan_w: 1571
forward:
  dw: [0.00501, -0.482]
  dx: [0.00555, -0.473]
  dy: [0.00123, -0.118]
rotation:
  left: [0.0, 60.0, 0.0]
  right: [0.0, -60.0, 0.0]
# The paper uses its correction step in long-term simulation (Sect. 3.2.2). On the simulated
# collection (make models, seed 0) it also helps these coefficients: 50-step errors x 21.8 -> 17.8,
# w 21.9 -> 18.6 px, y 5.0 -> 5.4 px (x/35.5 + y/4.75 + w/17.0: 2.95 -> 2.73).
correction_step: true
fit:
  n_examples: 13000
  n_forward: 6300
  n_left: 3100
  n_right: 3600
  fifty_step_mae_px:
    without_correction: {x: 35.5, y: 4.75, w: 17.0}
    with_correction: {x: 40.6, y: 4.16, w: 16.3}
provenance: {source: 'paper Sect. 3.2.1, coefficients as printed', dataset: null, date: null}
# The paper's tactile threshold (Sect. 3.2.3): where ITS camera saw an obstacle at its 0.30 m bumper
# ring. Our camera: 0.48 m centre distance (tools/fm/tactile.py derives ours for fm.yaml).
tactile: {w: 215.0, clearance_m: 0.3, source: 'paper Sect. 3.2.3, as printed'}
