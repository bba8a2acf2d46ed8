# bent; chain gaps (m): 0.31 0.17 0.28 0.43 0.40 0.40 0.27 0.47 0.98; exit gap(s) at 9; colours free
name: corridor-19
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.773, y: 0.006, color: yellow}
  - {x: -0.751, y: 0.713, color: red}
  - {x: -0.619, y: 1.272, color: green}
  - {x: -0.443, y: 1.924, color: green}
  - {x: -0.249, y: 2.728, color: yellow}
  - {x: 0.542, y: 2.821, color: green}
  - {x: 1.337, y: 2.848, color: red}
  - {x: 1.408, y: 2.186, color: red}
  - {x: 1.154, y: 1.356, color: yellow}
  - {x: 0.954, y: -0.006, color: yellow}
