# FM set-up: 1 obstacle(s), distance 3.0 m, orientation 216 deg
name: fm-078
robot: {x: 0.000, y: 0.000, theta_deg: -54.000}
obstacles:
  - {x: 0.000, y: 3.000, color: yellow}
