# FM set-up: 2 obstacle(s), distance 2.5 m, orientation 168 deg
name: fm-061
robot: {x: 0.000, y: 0.000, theta_deg: -102.000}
obstacles:
  - {x: 0.000, y: 2.500, color: red}
  - {x: -0.483, y: 0.129, color: green}
