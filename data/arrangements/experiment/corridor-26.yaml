# funnel; chain gaps (m): 0.22 0.23 0.17 0.34 0.43 0.30 0.09 0.30 0.94; exit gap(s) at 9
name: corridor-26
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.095, y: 0.011, color: red}
  - {x: -0.851, y: 0.585, color: yellow}
  - {x: -0.794, y: 1.208, color: red}
  - {x: -0.634, y: 1.760, color: green}
  - {x: -0.406, y: 2.465, color: yellow}
  - {x: 0.428, y: 2.493, color: green}
  - {x: 1.127, y: 2.506, color: yellow}
  - {x: 1.256, y: 2.033, color: green}
  - {x: 1.167, y: 1.336, color: red}
  - {x: 1.087, y: 0.001, color: red}
