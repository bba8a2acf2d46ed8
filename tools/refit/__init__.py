"""Tools around ``python -m robot refit`` (robot/refit/)."""
