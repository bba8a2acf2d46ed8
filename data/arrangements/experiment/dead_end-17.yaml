# straight; chain gaps (m): 0.28 0.34 0.47 0.16 0.24 0.21 0.32 0.35 0.49; colours free
name: dead_end-17
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.909, y: -0.006, color: yellow}
  - {x: -0.891, y: 0.676, color: red}
  - {x: -0.887, y: 1.414, color: green}
  - {x: -0.938, y: 2.286, color: yellow}
  - {x: -0.388, y: 2.399, color: green}
  - {x: 0.246, y: 2.346, color: yellow}
  - {x: 0.858, y: 2.326, color: green}
  - {x: 1.078, y: 1.639, color: red}
  - {x: 1.111, y: 0.894, color: red}
  - {x: 1.090, y: 0.001, color: green}
