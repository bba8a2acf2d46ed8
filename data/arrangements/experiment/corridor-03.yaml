# bent; chain gaps (m): 0.14 0.43 0.92 0.39 0.29 0.10 0.54 0.27 0.50; exit gap(s) at 3; colours free
name: corridor-03
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.840, y: -0.007, color: green}
  - {x: -0.786, y: 0.535, color: green}
  - {x: -0.827, y: 1.363, color: yellow}
  - {x: -0.468, y: 2.637, color: green}
  - {x: 0.319, y: 2.681, color: green}
  - {x: 1.007, y: 2.656, color: red}
  - {x: 1.470, y: 2.455, color: red}
  - {x: 1.185, y: 1.558, color: red}
  - {x: 1.045, y: 0.906, color: red}
  - {x: 1.102, y: 0.005, color: red}
