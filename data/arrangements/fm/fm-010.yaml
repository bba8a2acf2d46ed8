# FM set-up: 1 obstacle(s), distance 1.0 m, orientation 24 deg
name: fm-010
robot: {x: 0.000, y: 0.000, theta_deg: 114.000}
obstacles:
  - {x: 0.000, y: 1.000, color: red}
