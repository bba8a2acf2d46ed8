# offset; chain gaps (m): 0.27 0.39 0.38 0.17 0.21 0.34 0.21 0.93 0.20; exit gap(s) at 8
name: corridor-24
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.988, y: -0.007, color: green}
  - {x: -0.998, y: 0.659, color: red}
  - {x: -0.776, y: 1.422, color: yellow}
  - {x: -0.530, y: 2.161, color: red}
  - {x: -0.072, y: 2.493, color: green}
  - {x: 0.538, y: 2.451, color: green}
  - {x: 1.277, y: 2.427, color: yellow}
  - {x: 1.332, y: 1.824, color: green}
  - {x: 0.854, y: 0.583, color: green}
  - {x: 0.879, y: -0.016, color: red}
