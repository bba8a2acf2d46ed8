# offset; chain gaps (m): 0.31 0.22 0.25 0.09 0.27 0.23 0.29 0.23 0.23; colours free
name: dead_end-08
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.077, y: 0.016, color: red}
  - {x: -1.133, y: 0.722, color: green}
  - {x: -1.352, y: 1.300, color: green}
  - {x: -1.406, y: 1.950, color: red}
  - {x: -0.942, y: 2.099, color: red}
  - {x: -0.276, y: 2.104, color: green}
  - {x: 0.304, y: 1.869, color: yellow}
  - {x: 0.538, y: 1.223, color: red}
  - {x: 0.709, y: 0.619, color: green}
  - {x: 0.704, y: -0.009, color: green}
