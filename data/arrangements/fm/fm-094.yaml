# FM set-up: 1 obstacle(s), distance 3.0 m, orientation 264 deg
name: fm-094
robot: {x: 0.000, y: 0.000, theta_deg: -6.000}
obstacles:
  - {x: 0.000, y: 3.000, color: red}
