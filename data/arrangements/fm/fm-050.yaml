# FM set-up: 2 obstacle(s), distance 1.0 m, orientation 144 deg
name: fm-050
robot: {x: 0.000, y: 0.000, theta_deg: -126.000}
obstacles:
  - {x: 0.000, y: 1.000, color: green}
  - {x: -2.898, y: 0.776, color: yellow}
