# funnel; chain gaps (m): 0.41 0.49 0.14 0.32 0.28 0.17 0.18 0.41 0.50; colours free
name: dead_end-14
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.092, y: 0.000, color: green}
  - {x: -1.301, y: 0.784, color: green}
  - {x: -1.711, y: 1.569, color: red}
  - {x: -1.223, y: 1.803, color: red}
  - {x: -0.504, y: 1.748, color: yellow}
  - {x: 0.173, y: 1.767, color: red}
  - {x: 0.738, y: 1.783, color: green}
  - {x: 1.298, y: 1.624, color: yellow}
  - {x: 1.007, y: 0.871, color: green}
  - {x: 0.768, y: 0.002, color: red}
