# FM set-up: 2 obstacle(s), distance 1.0 m, orientation 240 deg
name: fm-082
robot: {x: 0.000, y: 0.000, theta_deg: -30.000}
obstacles:
  - {x: 0.000, y: 1.000, color: red}
  - {x: -2.898, y: 0.776, color: green}
