# funnel; chain gaps (m): 0.23 0.91 0.19 0.43 0.26 0.27 0.47 0.30 0.16; exit gap(s) at 2; colours free
name: corridor-06
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.701, y: 0.018, color: red}
  - {x: -0.966, y: 0.591, color: yellow}
  - {x: -1.421, y: 1.816, color: red}
  - {x: -1.514, y: 2.402, color: green}
  - {x: -0.684, y: 2.355, color: green}
  - {x: -0.023, y: 2.418, color: red}
  - {x: 0.544, y: 2.057, color: green}
  - {x: 0.755, y: 1.217, color: red}
  - {x: 0.922, y: 0.536, color: red}
  - {x: 1.059, y: -0.008, color: yellow}
