# FM set-up: 2 obstacle(s), distance 1.0 m, orientation 192 deg
name: fm-066
robot: {x: 0.000, y: 0.000, theta_deg: -78.000}
obstacles:
  - {x: 0.000, y: 1.000, color: yellow}
  - {x: -2.898, y: 0.776, color: red}
