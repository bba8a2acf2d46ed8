# FM set-up: 1 obstacle(s), distance 4.0 m, orientation 216 deg
name: fm-080
robot: {x: 0.000, y: 0.000, theta_deg: -54.000}
obstacles:
  - {x: 0.000, y: 4.000, color: green}
