# FM set-up: 2 obstacle(s), distance 3.5 m, orientation 216 deg
name: fm-079
robot: {x: 0.000, y: 0.000, theta_deg: -54.000}
obstacles:
  - {x: 0.000, y: 3.500, color: red}
  - {x: 1.449, y: 0.388, color: green}
