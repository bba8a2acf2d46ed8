# FM set-up: 1 obstacle(s), distance 3.0 m, orientation 168 deg
name: fm-062
robot: {x: 0.000, y: 0.000, theta_deg: -102.000}
obstacles:
  - {x: 0.000, y: 3.000, color: green}
