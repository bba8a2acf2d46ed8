# bent; chain gaps (m): 0.30 0.55 0.28 0.48 0.21 0.38 0.27 0.26 0.35; colours free
name: dead_end-03
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.146, y: -0.007, color: yellow}
  - {x: -1.165, y: 0.692, color: green}
  - {x: -1.352, y: 1.621, color: red}
  - {x: -1.514, y: 2.282, color: red}
  - {x: -0.638, y: 2.250, color: green}
  - {x: -0.031, y: 2.336, color: red}
  - {x: 0.675, y: 2.009, color: yellow}
  - {x: 0.952, y: 1.398, color: yellow}
  - {x: 1.050, y: 0.744, color: red}
  - {x: 1.058, y: -0.004, color: yellow}
