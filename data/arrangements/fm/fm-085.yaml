# FM set-up: 1 obstacle(s), distance 2.5 m, orientation 240 deg
name: fm-085
robot: {x: 0.000, y: 0.000, theta_deg: -30.000}
obstacles:
  - {x: 0.000, y: 2.500, color: red}
