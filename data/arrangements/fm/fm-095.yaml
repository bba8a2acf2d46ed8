# FM set-up: 2 obstacle(s), distance 3.5 m, orientation 264 deg
name: fm-095
robot: {x: 0.000, y: 0.000, theta_deg: -6.000}
obstacles:
  - {x: 0.000, y: 3.500, color: green}
  - {x: 1.449, y: 0.388, color: yellow}
