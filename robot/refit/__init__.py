"""``refit``: the forward models, the correction and the inverse model refitted from the supervisor's
own recordings (robot/files/recording.py), scored against the current ones on the newest part of
the recordings, and installed only when better beyond noise (docs/design.md "Refit")."""
