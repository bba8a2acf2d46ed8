# FM set-up: 1 obstacle(s), distance 3.5 m, orientation 48 deg
name: fm-023
robot: {x: 0.000, y: 0.000, theta_deg: 138.000}
obstacles:
  - {x: 0.000, y: 3.500, color: green}
