# The changed robot of docs/results.md "Refit on a changed robot" (issue 24, item 4): the lab camera and
# robot (data/config-lab.yaml) moved away from what the lab's models were fitted on, models/lab/:
#   - the executed forward step 15 % longer than models/lab/fm.yaml's step_m 0.0733 m: 0.0843 m on
#     average. The lab profile's motion scales the executed step by forward_fraction x (1 + noise) x
#     (1 + forward_bias -0.03 + slip), noise and slip of mean 0, so 0.1 m x 0.86905 x 0.97 = 0.0843 m;
#   - turns of 12 deg executed of the commanded 15: turn_fraction x (1 + turn_bias 0.02) x 15 deg =
#     0.78431 x 1.02 x 15 = 12.0 deg (the lab's models know 0.9133 x 1.02 x 15 = 13.97 deg);
#   - the mirror knocked 4 px further off camera.calibration than the lab's 3 px (7 px, the lab's direction),
#     which perception.mirror_find (track) follows.
# tools/refit/study.py checks these figures in the simulator and reproduces the study.
# The shipped models stay the lab's; a study run names its own model sets on the command line.
sim:
  profile: lab
  forward_fraction: 0.86905
  turn_fraction: 0.78431
camera:
  sim:
    profile: lab
    effects:
      mirror_offset_px: 7.0
correction:
  model: models/lab/correction.yaml
forward:
  model: models/lab/fm.yaml
im:
  model: models/lab/im.npz
