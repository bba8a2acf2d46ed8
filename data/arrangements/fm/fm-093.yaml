# FM set-up: 2 obstacle(s), distance 2.5 m, orientation 264 deg
name: fm-093
robot: {x: 0.000, y: 0.000, theta_deg: -6.000}
obstacles:
  - {x: 0.000, y: 2.500, color: yellow}
  - {x: -0.483, y: 0.129, color: red}
