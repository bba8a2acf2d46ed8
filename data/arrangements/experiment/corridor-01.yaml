# straight; chain gaps (m): 0.30 0.37 0.49 0.14 0.15 0.42 0.19 0.39 1.07; exit gap(s) at 9; colours free
name: corridor-01
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.890, y: -0.012, color: red}
  - {x: -0.842, y: 0.690, color: yellow}
  - {x: -0.904, y: 1.457, color: green}
  - {x: -0.884, y: 2.342, color: yellow}
  - {x: -0.695, y: 2.846, color: yellow}
  - {x: -0.148, y: 2.835, color: green}
  - {x: 0.671, y: 2.820, color: red}
  - {x: 0.773, y: 2.237, color: yellow}
  - {x: 0.870, y: 1.453, color: green}
  - {x: 0.771, y: -0.017, color: green}
