# bent; chain gaps (m): 0.21 0.17 0.50 0.42 1.06 0.11 0.47 0.33 0.24; exit gap(s) at 5
name: corridor-31
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.768, y: -0.015, color: yellow}
  - {x: -0.794, y: 0.594, color: green}
  - {x: -0.619, y: 1.140, color: green}
  - {x: -0.210, y: 1.937, color: yellow}
  - {x: 0.231, y: 2.629, color: red}
  - {x: 1.695, y: 2.644, color: green}
  - {x: 1.713, y: 2.137, color: red}
  - {x: 1.363, y: 1.336, color: yellow}
  - {x: 1.088, y: 0.656, color: red}
  - {x: 1.090, y: 0.014, color: green}
