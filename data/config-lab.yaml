# The lab camera and robot (docs/simulated-world.md Sect. 12: interlacing, uneven light, shading,
# paint and size spread, a leaning camera and an offset mirror, wheel slip and bias) with the models
# fitted on them, in models/lab/:
#   python -m tools.make_models --config data/config-lab.yaml --out-models models/lab --no-plots
# Everything else is config.yaml's.  Use: make experiment CONFIG=data/config-lab.yaml ARGS="--out results/lab"
sim:
  profile: lab
camera:
  sim:
    profile: lab
correction:
  model: models/lab/correction.yaml
forward:
  model: models/lab/fm.yaml
im:
  model: models/lab/im.npz
