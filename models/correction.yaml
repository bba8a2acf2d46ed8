# Correction of the initial sensory state (paper Sect. 2.2.2) fitted on OUR camera (provenance.command:
# make models, or the same fit by tools.perception.fit_correction --write); the paper's coefficients
# (its camera) are in correction-paper.yaml. Format: robot/modelfiles/correction.py.
split_y: 135.0
far: [1.389672, 1.383779, -123.215763]
near: [3.602629, 1.879418, -435.937445]
y_from_w: [0.283488, 86.280729]
features: edges
color_scale: {green: 1.0198, red: 0.994, yellow: 0.9884}
fit:
  far: {r2: 0.9812, n: 12076, paper_r2: 0.97, paper_formula_rms_px: 5.765}
  near: {r2: 0.8687, n: 900, paper_r2: 0.8, paper_formula_rms_px: 21.534}
  y_from_w: {r2: 0.9637, n: 12976, paper_r2: 0.98, paper_formula_rms_px: 2.599}
provenance: {source: tools.perception.correction_fit, command: python -m tools.perception.fit_correction
    --write models/correction.yaml --out /tmp/w/corr/fig4-lab, seed: 0, n: 13000, per_frame: 4, segments_matched: 12976,
  obstacles_missed: 24, camera: 'robot/sim/omnicam.py (config camera.sim), segmented by robot/perception.py',
  data: 'fully visible obstacles, d uniform in [0.42, 4.0] m, bearing uniform (paper Sect. 2.2.2)', weighting: least
    squares of the relative error (weights 1 / w^2), color_scale: median true width / w~ of each colour
    over that of all, features: sub-pixel top and bottom edges (pta/segment.py edge_rows)}
