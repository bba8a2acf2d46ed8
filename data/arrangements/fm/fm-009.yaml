# FM set-up: 2 obstacle(s), distance 0.5 m, orientation 24 deg
name: fm-009
robot: {x: 0.000, y: 0.000, theta_deg: 114.000}
obstacles:
  - {x: 0.000, y: 0.500, color: yellow}
  - {x: -2.415, y: 0.647, color: red}
