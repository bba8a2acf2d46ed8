# FM set-up: 2 obstacle(s), distance 2.5 m, orientation 216 deg
name: fm-077
robot: {x: 0.000, y: 0.000, theta_deg: -54.000}
obstacles:
  - {x: 0.000, y: 2.500, color: green}
  - {x: -0.483, y: 0.129, color: yellow}
