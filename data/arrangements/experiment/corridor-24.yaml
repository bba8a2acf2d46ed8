# offset; chain gaps (m): 0.29 0.42 0.35 0.11 1.04 0.18 0.51 0.22 0.31; exit gap(s) at 5; colours free
name: corridor-24
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.925, y: 0.019, color: green}
  - {x: -0.999, y: 0.703, color: green}
  - {x: -1.325, y: 1.451, color: yellow}
  - {x: -1.330, y: 2.202, color: yellow}
  - {x: -1.156, y: 2.678, color: green}
  - {x: 0.288, y: 2.650, color: yellow}
  - {x: 0.616, y: 2.177, color: yellow}
  - {x: 0.724, y: 1.276, color: yellow}
  - {x: 0.996, y: 0.719, color: green}
  - {x: 1.021, y: 0.011, color: red}
