# straight; chain gaps (m): 0.18 0.54 0.42 0.10 0.31 0.42 0.40 0.53 0.43; colours free
name: dead_end-09
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.050, y: 0.017, color: red}
  - {x: -1.044, y: 0.599, color: red}
  - {x: -1.069, y: 1.543, color: yellow}
  - {x: -1.025, y: 2.366, color: yellow}
  - {x: -0.574, y: 2.573, color: yellow}
  - {x: 0.140, y: 2.562, color: yellow}
  - {x: 0.955, y: 2.542, color: red}
  - {x: 0.999, y: 1.746, color: yellow}
  - {x: 0.996, y: 0.818, color: green}
  - {x: 0.975, y: -0.013, color: red}
