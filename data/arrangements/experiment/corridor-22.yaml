# funnel; chain gaps (m): 0.32 0.47 0.11 0.33 0.30 0.95 0.25 0.25 0.21; exit gap(s) at 6; colours free
name: corridor-22
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.637, y: 0.015, color: green}
  - {x: -0.916, y: 0.678, color: red}
  - {x: -1.244, y: 1.479, color: red}
  - {x: -1.093, y: 1.971, color: red}
  - {x: -0.364, y: 1.897, color: yellow}
  - {x: 0.332, y: 1.841, color: yellow}
  - {x: 1.677, y: 1.797, color: red}
  - {x: 1.442, y: 1.196, color: green}
  - {x: 1.254, y: 0.578, color: green}
  - {x: 1.038, y: 0.011, color: red}
