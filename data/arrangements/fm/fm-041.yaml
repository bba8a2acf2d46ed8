# FM set-up: 2 obstacle(s), distance 0.5 m, orientation 120 deg
name: fm-041
robot: {x: 0.000, y: 0.000, theta_deg: -150.000}
obstacles:
  - {x: 0.000, y: 0.500, color: green}
  - {x: -2.415, y: 0.647, color: yellow}
