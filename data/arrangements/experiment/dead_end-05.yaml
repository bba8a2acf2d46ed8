# straight; chain gaps (m): 0.35 0.47 0.19 0.31 0.12 0.26 0.27 0.34 0.26; colours free
name: dead_end-05
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.137, y: 0.011, color: green}
  - {x: -1.091, y: 0.761, color: yellow}
  - {x: -1.131, y: 1.634, color: yellow}
  - {x: -0.882, y: 2.174, color: yellow}
  - {x: -0.173, y: 2.168, color: yellow}
  - {x: 0.346, y: 2.156, color: yellow}
  - {x: 0.995, y: 2.044, color: yellow}
  - {x: 1.037, y: 1.380, color: green}
  - {x: 1.030, y: 0.645, color: yellow}
  - {x: 1.010, y: -0.017, color: yellow}
