# bent; chain gaps (m): 0.47 0.15 0.35 0.11 0.37 0.45 0.39 0.31 0.30; colours free
name: dead_end-19
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.133, y: 0.001, color: red}
  - {x: -1.122, y: 0.875, color: red}
  - {x: -1.157, y: 1.420, color: red}
  - {x: -1.318, y: 2.151, color: green}
  - {x: -0.806, y: 2.164, color: green}
  - {x: -0.034, y: 2.118, color: yellow}
  - {x: 0.819, y: 2.146, color: red}
  - {x: 1.079, y: 1.397, color: green}
  - {x: 1.149, y: 0.695, color: yellow}
  - {x: 1.098, y: -0.005, color: green}
