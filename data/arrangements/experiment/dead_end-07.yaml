# bent; chain gaps (m): 0.37 0.30 0.42 0.30 0.28 0.23 0.32 0.31 0.50; colours free
name: dead_end-07
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.130, y: 0.015, color: green}
  - {x: -1.151, y: 0.785, color: yellow}
  - {x: -1.352, y: 1.454, color: green}
  - {x: -1.601, y: 2.236, color: red}
  - {x: -0.899, y: 2.201, color: yellow}
  - {x: -0.222, y: 2.215, color: yellow}
  - {x: 0.408, y: 2.224, color: yellow}
  - {x: 0.718, y: 1.570, color: green}
  - {x: 0.912, y: 0.889, color: green}
  - {x: 1.006, y: -0.003, color: red}
