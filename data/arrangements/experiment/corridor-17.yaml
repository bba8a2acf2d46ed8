# straight; chain gaps (m): 0.54 0.95 0.19 0.24 0.34 0.11 0.32 0.10 0.46; exit gap(s) at 2
name: corridor-17
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.137, y: 0.003, color: green}
  - {x: -1.142, y: 0.939, color: yellow}
  - {x: -1.120, y: 2.292, color: red}
  - {x: -0.586, y: 2.535, color: yellow}
  - {x: 0.057, y: 2.492, color: red}
  - {x: 0.797, y: 2.538, color: yellow}
  - {x: 0.999, y: 2.068, color: green}
  - {x: 0.980, y: 1.352, color: yellow}
  - {x: 0.964, y: 0.849, color: red}
  - {x: 0.991, y: -0.015, color: green}
