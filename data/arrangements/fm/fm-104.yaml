# FM set-up: 2 obstacle(s), distance 4.0 m, orientation 288 deg
name: fm-104
robot: {x: 0.000, y: 0.000, theta_deg: 18.000}
obstacles:
  - {x: 0.000, y: 4.000, color: green}
  - {x: 1.932, y: 0.518, color: yellow}
