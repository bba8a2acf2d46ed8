# straight; chain gaps (m): 0.34 0.38 0.43 0.28 0.13 0.12 0.35 0.14 0.51; colours free
name: dead_end-01
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.943, y: -0.003, color: yellow}
  - {x: -0.964, y: 0.737, color: green}
  - {x: -0.897, y: 1.510, color: green}
  - {x: -0.814, y: 2.338, color: green}
  - {x: -0.135, y: 2.351, color: yellow}
  - {x: 0.393, y: 2.330, color: red}
  - {x: 0.899, y: 2.217, color: red}
  - {x: 0.970, y: 1.467, color: yellow}
  - {x: 0.938, y: 0.924, color: yellow}
  - {x: 0.960, y: 0.019, color: green}
