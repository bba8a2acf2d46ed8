# offset; chain gaps (m): 0.16 0.16 0.40 0.15 0.18 0.30 0.23 0.38 0.16; colours free
name: dead_end-12
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.822, y: 0.013, color: red}
  - {x: -0.841, y: 0.572, color: yellow}
  - {x: -0.525, y: 1.035, color: green}
  - {x: -0.092, y: 1.713, color: green}
  - {x: 0.437, y: 1.874, color: green}
  - {x: 1.021, y: 1.882, color: yellow}
  - {x: 1.714, y: 1.827, color: red}
  - {x: 1.479, y: 1.242, color: green}
  - {x: 1.076, y: 0.572, color: yellow}
  - {x: 1.028, y: 0.018, color: green}
