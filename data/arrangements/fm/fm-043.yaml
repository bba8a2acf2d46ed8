# FM set-up: 2 obstacle(s), distance 1.5 m, orientation 120 deg
name: fm-043
robot: {x: 0.000, y: 0.000, theta_deg: -150.000}
obstacles:
  - {x: 0.000, y: 1.500, color: red}
  - {x: 3.381, y: 0.906, color: green}
