# FM set-up: 1 obstacle(s), distance 2.0 m, orientation 120 deg
name: fm-044
robot: {x: 0.000, y: 0.000, theta_deg: -150.000}
obstacles:
  - {x: 0.000, y: 2.000, color: green}
