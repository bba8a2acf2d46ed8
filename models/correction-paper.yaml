# The paper's correction of the initial sensory state (Schenck, Hasenbein, Moeller, Sect. 2.2.2),
# fitted on 13,000 segments of ITS camera. Written by hand from the paper, not by make models;
# format: robot/modelfiles/correction.py. Use it with config correction.model: models/correction-paper.yaml.
split_y: 135.0
far: [2.12, 1.35, -197.6]
near: [3.53, -0.039, -291.4]
y_from_w: [0.265, 87.0]
fit:
  far: {r2: 0.97}
  near: {r2: 0.80}
  y_from_w: {r2: 0.98}
  n: 13000
provenance: {source: 'paper Sect. 2.2.2, coefficients as printed', camera: "the paper's Pioneer 3-DX omnidirectional camera"}
