# FM set-up: 1 obstacle(s), distance 2.0 m, orientation 216 deg
name: fm-076
robot: {x: 0.000, y: 0.000, theta_deg: -54.000}
obstacles:
  - {x: 0.000, y: 2.000, color: red}
