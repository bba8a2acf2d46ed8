# FM set-up: 2 obstacle(s), distance 0.5 m, orientation 216 deg
name: fm-073
robot: {x: 0.000, y: 0.000, theta_deg: -54.000}
obstacles:
  - {x: 0.000, y: 0.500, color: red}
  - {x: -2.415, y: 0.647, color: green}
