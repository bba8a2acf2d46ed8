# offset; chain gaps (m): 0.22 1.00 0.10 0.41 0.31 0.10 0.48 0.29 0.20; exit gap(s) at 2; colours free
name: corridor-16
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.095, y: 0.019, color: red}
  - {x: -1.117, y: 0.634, color: red}
  - {x: -1.711, y: 1.904, color: green}
  - {x: -1.654, y: 2.396, color: green}
  - {x: -0.840, y: 2.435, color: red}
  - {x: -0.133, y: 2.398, color: red}
  - {x: 0.160, y: 1.987, color: red}
  - {x: 0.666, y: 1.268, color: red}
  - {x: 0.810, y: 0.593, color: yellow}
  - {x: 0.801, y: -0.009, color: yellow}
