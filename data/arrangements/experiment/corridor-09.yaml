# straight; chain gaps (m): 0.48 0.86 0.29 0.21 0.24 0.10 0.51 0.52 0.23; exit gap(s) at 2; colours free
name: corridor-09
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.755, y: -0.015, color: green}
  - {x: -0.779, y: 0.861, color: green}
  - {x: -0.784, y: 2.119, color: red}
  - {x: -0.476, y: 2.739, color: yellow}
  - {x: 0.133, y: 2.760, color: yellow}
  - {x: 0.770, y: 2.740, color: green}
  - {x: 1.177, y: 2.449, color: yellow}
  - {x: 1.174, y: 1.541, color: yellow}
  - {x: 1.139, y: 0.622, color: green}
  - {x: 1.138, y: -0.010, color: red}
