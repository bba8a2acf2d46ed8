# The changed robot of docs/results.md "Refit on a changed robot" (issue 24, item 4): the default (lab) camera
# and robot moved away from what the default models (models/) were fitted on:
#   - the executed forward step 15 % longer than models/fm.yaml's step_m 0.0733 m: 0.0843 m on
#     average. The lab profile's motion scales the executed step by forward_fraction x (1 + noise) x
#     (1 + forward_bias -0.03 + slip), noise and slip of mean 0, so 0.1 m x 0.86905 x 0.97 = 0.0843 m;
#   - turns of 12 deg executed of the commanded 15: turn_fraction x (1 + turn_bias 0.02) x 15 deg =
#     0.78431 x 1.02 x 15 = 12.0 deg (the models know 0.9133 x 1.02 x 15 = 13.97 deg);
#   - the mirror knocked 4 px further off than the lab's 3 px (7 px from its nominal centre, the lab's
#     direction), so 4 px off camera.calibration, which perception.mirror_find (track) follows.
# tools/refit/study.py checks these figures in the simulator and reproduces the study.
# The models stay the default's; a study run names its own model sets on the command line.
sim:
  forward_fraction: 0.86905
  turn_fraction: 0.78431
camera:
  sim:
    effects:
      mirror_offset_px: 7.0
