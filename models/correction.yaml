# Correction of the initial sensory state (paper Sect. 2.2.2) fitted on OUR camera (provenance.command:
# make models, or the same fit by tools.perception.fit_correction --write); the paper's coefficients
# (its camera) are in correction-paper.yaml. Format: robot/modelfiles/correction.py.
split_y: 135.0
far: [1.557551, 1.41418, -140.496335]
near: [3.741626, 1.926503, -457.179584]
y_from_w: [0.283278, 86.270213]
features: edges
fit:
  far: {r2: 0.9852, n: 12079, paper_r2: 0.97, paper_formula_rms_px: 5.971}
  near: {r2: 0.8711, n: 899, paper_r2: 0.8, paper_formula_rms_px: 21.314}
  y_from_w: {r2: 0.9601, n: 12978, paper_r2: 0.98, paper_formula_rms_px: 2.707}
provenance: {source: tools.perception.correction_fit, command: python -m tools.make_models --seed 0 --plots
    docs, seed: 0, n: 13000, per_frame: 4, segments_matched: 12978, obstacles_missed: 22, camera: 'robot/sim/omnicam.py
    (config camera.sim), segmented by robot/perception.py', data: 'fully visible obstacles, d uniform
    in [0.42, 4.0] m, bearing uniform (paper Sect. 2.2.2)', features: sub-pixel top and bottom edges (pta/segment.py
    edge_rows)}
