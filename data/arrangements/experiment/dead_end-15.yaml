# bent; chain gaps (m): 0.34 0.36 0.49 0.17 0.27 0.21 0.16 0.50 0.46; colours free
name: dead_end-15
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.023, y: -0.001, color: green}
  - {x: -0.980, y: 0.740, color: green}
  - {x: -0.735, y: 1.464, color: yellow}
  - {x: -0.435, y: 2.306, color: red}
  - {x: 0.131, y: 2.287, color: green}
  - {x: 0.798, y: 2.194, color: yellow}
  - {x: 1.408, y: 2.270, color: red}
  - {x: 1.380, y: 1.707, color: green}
  - {x: 1.071, y: 0.858, color: yellow}
  - {x: 1.028, y: 0.003, color: red}
