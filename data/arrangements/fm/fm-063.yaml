# FM set-up: 2 obstacle(s), distance 3.5 m, orientation 168 deg
name: fm-063
robot: {x: 0.000, y: 0.000, theta_deg: -102.000}
obstacles:
  - {x: 0.000, y: 3.500, color: yellow}
  - {x: 1.449, y: 0.388, color: red}
