# The paper's corridor criterion as printed (Sect. 3.4): a trial that survives 60 moves without a
# collision, with at most 20 turns and |left - right| <= 10, is a corridor, and the first predicted
# collision ends a trial (no collision veto); the PARTIAL restart branches from the previous trial
# with 3 rotations in a random direction (Sect. 4.1.3).  Everything else
# (the camera's and the robot's calibrations: correction, forward model, tactile threshold) stays
# as config.yaml has it; for the paper's calibrations too add
#   correction: {model: models/correction-paper.yaml}
# Use: make experiment CONFIG=data/config-paper.yaml ARGS="--out results/paper"
simulate:
  max_steps: 60
  min_progress_m: null
  clear_ahead_deg: null
  max_retreat_m: null
  collision_veto: false
  partial_from: previous
  partial_turns: random
  partial_rotations_max: 3
  partial_schedule: []
