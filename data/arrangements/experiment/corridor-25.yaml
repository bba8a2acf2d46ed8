# straight; chain gaps (m): 0.29 0.96 0.40 0.18 0.36 0.31 0.38 0.90 0.33; exit gap(s) at 2, 8
name: corridor-25
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.994, y: 0.000, color: yellow}
  - {x: -1.047, y: 0.691, color: yellow}
  - {x: -0.960, y: 2.047, color: green}
  - {x: -1.002, y: 2.847, color: yellow}
  - {x: -0.426, y: 2.871, color: yellow}
  - {x: 0.332, y: 2.884, color: yellow}
  - {x: 1.041, y: 2.815, color: red}
  - {x: 1.041, y: 2.035, color: green}
  - {x: 1.068, y: 0.733, color: red}
  - {x: 1.042, y: 0.008, color: green}
