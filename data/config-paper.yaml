# The paper's corridor criterion as printed (Sect. 3.4): a trial that survives 60 moves without a
# collision, with at most 20 turns and |left - right| <= 10, is a corridor, and the first predicted
# collision ends a trial (no collision veto); a run has up to 30 trials, a trial stops after 300 IM
# invocations (Sect. 4.1.2); the PARTIAL restart branches from the previous trial with 3 rotations
# in a random direction (Sect. 4.1.3), none aimed at an opening.  This profile names every setting of the criterion and the
# limits (the table in pta/simulate_settings.py), also where the paper's value is config.yaml's.
# Everything else (the camera's and the robot's calibrations: correction, forward model, tactile
# threshold, dead reckoning) stays as config.yaml has it: the paper's tactile threshold, 215 px,
# is its camera's (a 0.30 m bumper ring, Sect. 3.2.3); ours comes from the FM file.  For the
# paper's calibrations too add
#   correction: {model: models/correction-paper.yaml}
# Use: make experiment CONFIG=data/config-paper.yaml ARGS="--out results/paper"
simulate:
  max_trials: 30
  max_steps: 60
  max_im_invocations: 300
  collision_veto: false
  partial_from: previous
  partial_turns: random
  partial_rotations_min: 3
  partial_rotations_max: 3
  partial_schedule: []
  partial_aim: 0
  partial_aim_gap_m: 0.7
  max_turns: 20
  max_turn_imbalance: 10
  max_w_px: null
  max_retreat_m: null
  min_progress_m: null
  progress_from: start
  approach_mouth_m: null
  max_net_rotation_deg: null
  clear_ahead_deg: null
  trials_to_agree: 1
