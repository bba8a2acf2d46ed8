# Correction of the initial sensory state (paper Sect. 2.2.2) fitted on OUR camera (provenance.command:
# make models, or the same fit by tools.perception.fit_correction --write); the paper's coefficients
# (its camera) are in correction-paper.yaml. Format: robot/modelfiles/correction.py.
split_y: 135.0
far: [2.671141, 0.235814, -226.157356]
near: [2.779964, -0.042169, -227.171989]
y_from_w: [0.283129, 86.043282]
features: edges
fit:
  far: {r2: 0.9992, n: 12115, paper_r2: 0.97, paper_formula_rms_px: 4.972}
  near: {r2: 0.9989, n: 885, paper_r2: 0.8, paper_formula_rms_px: 6.123}
  y_from_w: {r2: 0.9968, n: 13000, paper_r2: 0.98, paper_formula_rms_px: 1.077}
provenance: {source: tools.perception.correction_fit, command: python -m tools.perception.fit_correction
    --seed 0 --n 13000 --out out/fig4 --write models/correction.yaml, seed: 0, n: 13000, per_frame: 4,
  segments_matched: 13000, obstacles_missed: 0, camera: 'robot/sim/omnicam.py (config camera.sim), segmented
    by robot/perception.py', data: 'fully visible obstacles, d uniform in [0.42, 4.0] m, bearing uniform
    (paper Sect. 2.2.2)', features: sub-pixel top and bottom edges (pta/segment.py edge_rows)}
