# FM set-up: 2 obstacle(s), distance 2.0 m, orientation 336 deg
name: fm-116
robot: {x: 0.000, y: 0.000, theta_deg: 66.000}
obstacles:
  - {x: 0.000, y: 2.000, color: green}
  - {x: 3.864, y: 1.035, color: yellow}
