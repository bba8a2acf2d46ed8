# FM set-up: 1 obstacle(s), distance 0.5 m, orientation 48 deg
name: fm-017
robot: {x: 0.000, y: 0.000, theta_deg: 138.000}
obstacles:
  - {x: 0.000, y: 0.500, color: green}
