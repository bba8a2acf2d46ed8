# funnel; chain gaps (m): 0.30 0.45 0.99 0.52 0.47 0.30 0.38 0.38 0.45; exit gap(s) at 3; colours free
name: corridor-18
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.929, y: -0.008, color: yellow}
  - {x: -1.109, y: 0.672, color: green}
  - {x: -1.313, y: 1.493, color: green}
  - {x: -1.727, y: 2.821, color: yellow}
  - {x: -0.805, y: 2.801, color: green}
  - {x: 0.057, y: 2.885, color: red}
  - {x: 0.482, y: 2.330, color: green}
  - {x: 0.594, y: 1.562, color: red}
  - {x: 0.891, y: 0.838, color: yellow}
  - {x: 1.034, y: -0.002, color: yellow}
