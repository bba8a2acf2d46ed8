# FM set-up: 1 obstacle(s), distance 0.5 m, orientation 288 deg
name: fm-097
robot: {x: 0.000, y: 0.000, theta_deg: 18.000}
obstacles:
  - {x: 0.000, y: 0.500, color: red}
