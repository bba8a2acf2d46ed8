# FM set-up: 2 obstacle(s), distance 2.0 m, orientation 288 deg
name: fm-100
robot: {x: 0.000, y: 0.000, theta_deg: 18.000}
obstacles:
  - {x: 0.000, y: 2.000, color: red}
  - {x: 3.864, y: 1.035, color: green}
