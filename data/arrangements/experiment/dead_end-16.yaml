# offset; chain gaps (m): 0.44 0.49 0.30 0.21 0.21 0.31 0.40 0.19 0.46; colours free
name: dead_end-16
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.880, y: 0.017, color: yellow}
  - {x: -1.003, y: 0.851, color: yellow}
  - {x: -1.351, y: 1.668, color: red}
  - {x: -1.273, y: 2.359, color: yellow}
  - {x: -0.665, y: 2.368, color: green}
  - {x: -0.058, y: 2.398, color: yellow}
  - {x: 0.615, y: 2.176, color: yellow}
  - {x: 0.614, y: 1.373, color: green}
  - {x: 0.892, y: 0.847, color: red}
  - {x: 0.978, y: -0.012, color: yellow}
