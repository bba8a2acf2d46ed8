# FM set-up: 2 obstacle(s), distance 3.0 m, orientation 144 deg
name: fm-054
robot: {x: 0.000, y: 0.000, theta_deg: -126.000}
obstacles:
  - {x: 0.000, y: 3.000, color: yellow}
  - {x: -0.966, y: 0.259, color: red}
