# bent; chain gaps (m): 0.53 0.45 0.17 0.24 0.34 0.22 0.09 1.05 0.32; exit gap(s) at 8
name: corridor-19
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.052, y: -0.002, color: red}
  - {x: -1.065, y: 0.924, color: red}
  - {x: -0.953, y: 1.771, color: green}
  - {x: -0.846, y: 2.328, color: red}
  - {x: -0.276, y: 2.622, color: red}
  - {x: 0.461, y: 2.630, color: green}
  - {x: 1.084, y: 2.625, color: green}
  - {x: 1.231, y: 2.154, color: red}
  - {x: 1.049, y: 0.718, color: red}
  - {x: 1.066, y: 0.003, color: red}
