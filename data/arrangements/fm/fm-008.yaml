# FM set-up: 2 obstacle(s), distance 4.0 m, orientation 0 deg
name: fm-008
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: 0.000, y: 4.000, color: green}
  - {x: 1.932, y: 0.518, color: yellow}
