# Correction of the initial sensory state (paper Sect. 2.2.2) fitted on OUR camera (provenance.command:
# make models, or the same fit by tools.perception.fit_correction --write); the paper's coefficients
# (its camera) are in correction-paper.yaml. Format: robot/modelfiles/correction.py.
split_y: 135.0
far: [1.613232, 1.364078, -145.017903]
near: [3.733392, 1.920017, -455.716955]
y_from_w: [0.283488, 86.280729]
features: edges
fit:
  far: {r2: 0.9866, n: 12076, paper_r2: 0.97, paper_formula_rms_px: 5.765}
  near: {r2: 0.8726, n: 900, paper_r2: 0.8, paper_formula_rms_px: 21.534}
  y_from_w: {r2: 0.9637, n: 12976, paper_r2: 0.98, paper_formula_rms_px: 2.599}
provenance: {source: tools.perception.correction_fit, command: python -m tools.make_models --seed 0 --plots
    docs, seed: 0, n: 13000, per_frame: 4, segments_matched: 12976, obstacles_missed: 24, camera: 'robot/sim/omnicam.py
    (config camera.sim), segmented by robot/perception.py', data: 'fully visible obstacles, d uniform
    in [0.42, 4.0] m, bearing uniform (paper Sect. 2.2.2)', features: sub-pixel top and bottom edges (pta/segment.py
    edge_rows)}
