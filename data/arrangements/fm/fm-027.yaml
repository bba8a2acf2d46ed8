# FM set-up: 2 obstacle(s), distance 1.5 m, orientation 72 deg
name: fm-027
robot: {x: 0.000, y: 0.000, theta_deg: 162.000}
obstacles:
  - {x: 0.000, y: 1.500, color: yellow}
  - {x: 3.381, y: 0.906, color: red}
