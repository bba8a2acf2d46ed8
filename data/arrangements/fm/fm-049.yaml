# FM set-up: 1 obstacle(s), distance 0.5 m, orientation 144 deg
name: fm-049
robot: {x: 0.000, y: 0.000, theta_deg: -126.000}
obstacles:
  - {x: 0.000, y: 0.500, color: red}
