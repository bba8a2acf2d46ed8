# offset; chain gaps (m): 0.37 0.22 0.38 0.20 0.12 0.48 0.89 0.31 0.26; exit gap(s) at 7; colours free
name: corridor-12
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.098, y: 0.010, color: green}
  - {x: -1.126, y: 0.779, color: red}
  - {x: -0.989, y: 1.383, color: green}
  - {x: -0.594, y: 2.054, color: red}
  - {x: -0.286, y: 2.564, color: red}
  - {x: 0.227, y: 2.630, color: yellow}
  - {x: 1.111, y: 2.594, color: red}
  - {x: 0.840, y: 1.330, color: green}
  - {x: 0.668, y: 0.643, color: yellow}
  - {x: 0.689, y: -0.019, color: yellow}
