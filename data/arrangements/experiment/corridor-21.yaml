# straight; chain gaps (m): 0.24 0.32 0.21 0.26 0.21 0.26 0.14 0.45 0.92; exit gap(s) at 9; colours free
name: corridor-21
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.053, y: -0.018, color: yellow}
  - {x: -1.034, y: 0.617, color: red}
  - {x: -1.054, y: 1.333, color: green}
  - {x: -1.055, y: 1.938, color: green}
  - {x: -0.699, y: 2.492, color: red}
  - {x: -0.091, y: 2.523, color: red}
  - {x: 0.570, y: 2.500, color: yellow}
  - {x: 0.982, y: 2.149, color: yellow}
  - {x: 1.095, y: 1.310, color: red}
  - {x: 1.042, y: -0.012, color: green}
