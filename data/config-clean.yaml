# The clean camera and robot: exact geometry (no interlacing, even light, true paint and size, an
# upright camera and its mirror where the calibration says) and today's motion noise alone, with the
# models fitted on them, in models/clean/:
#   python -m tools.make_models --config data/config-clean.yaml --out-models models/clean --no-plots
# Everything else is config.yaml's (whose default is the lab camera and robot, docs/simulated-world.md
# Sect. 12).  Use: make experiment CONFIG=data/config-clean.yaml ARGS="--out results/clean"
sim:
  profile: clean
camera:
  calibration:  # the clean camera's mirror is where it was built to be (camera.sim.mirror)
    cx: 360.0
    cy: 288.0
    tilt_deg: 0.0  # and the camera upright
  sim:
    profile: clean
correction:
  model: models/clean/correction.yaml
forward:
  model: models/clean/fm.yaml
im:
  model: models/clean/im.npz
