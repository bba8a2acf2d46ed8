# FM set-up: 2 obstacle(s), distance 1.5 m, orientation 264 deg
name: fm-091
robot: {x: 0.000, y: 0.000, theta_deg: -6.000}
obstacles:
  - {x: 0.000, y: 1.500, color: red}
  - {x: 3.381, y: 0.906, color: green}
