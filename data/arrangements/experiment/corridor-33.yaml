# straight; chain gaps (m): 0.17 0.15 0.88 0.48 0.43 0.12 0.48 0.25 0.21; exit gap(s) at 3; colours free
name: corridor-33
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.085, y: -0.019, color: yellow}
  - {x: -1.091, y: 0.548, color: green}
  - {x: -1.090, y: 1.093, color: green}
  - {x: -1.049, y: 2.372, color: yellow}
  - {x: -0.171, y: 2.375, color: green}
  - {x: 0.657, y: 2.403, color: red}
  - {x: 1.106, y: 2.137, color: red}
  - {x: 1.143, y: 1.254, color: red}
  - {x: 1.150, y: 0.607, color: green}
  - {x: 1.147, y: -0.003, color: red}
