# FM set-up: 2 obstacle(s), distance 0.5 m, orientation 72 deg
name: fm-025
robot: {x: 0.000, y: 0.000, theta_deg: 162.000}
obstacles:
  - {x: 0.000, y: 0.500, color: red}
  - {x: -2.415, y: 0.647, color: green}
