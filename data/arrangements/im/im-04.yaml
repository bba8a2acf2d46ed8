# offset; chain gaps (m): 0.51 0.10 0.42 0.34 0.31 0.35 0.37 0.38 0.36
name: im-04
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.175, y: -0.009, color: red}
  - {x: -1.102, y: 0.899, color: red}
  - {x: -0.884, y: 1.344, color: green}
  - {x: -0.814, y: 2.156, color: red}
  - {x: -0.097, y: 2.318, color: red}
  - {x: 0.606, y: 2.259, color: yellow}
  - {x: 1.357, y: 2.241, color: red}
  - {x: 1.325, y: 1.474, color: green}
  - {x: 1.004, y: 0.761, color: red}
  - {x: 0.988, y: -0.002, color: green}
