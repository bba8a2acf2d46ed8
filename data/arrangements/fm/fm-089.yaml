# FM set-up: 2 obstacle(s), distance 0.5 m, orientation 264 deg
name: fm-089
robot: {x: 0.000, y: 0.000, theta_deg: -6.000}
obstacles:
  - {x: 0.000, y: 0.500, color: green}
  - {x: -2.415, y: 0.647, color: yellow}
