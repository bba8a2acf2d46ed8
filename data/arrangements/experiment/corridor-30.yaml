# funnel; chain gaps (m): 0.37 0.21 0.26 0.10 0.22 0.24 0.38 0.33 1.04; exit gap(s) at 9
name: corridor-30
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.082, y: -0.014, color: green}
  - {x: -1.304, y: 0.726, color: yellow}
  - {x: -1.511, y: 1.296, color: red}
  - {x: -1.652, y: 1.942, color: green}
  - {x: -1.585, y: 2.433, color: red}
  - {x: -0.968, y: 2.406, color: yellow}
  - {x: -0.329, y: 2.375, color: green}
  - {x: 0.420, y: 2.151, color: yellow}
  - {x: 0.497, y: 1.429, color: red}
  - {x: 0.672, y: 0.003, color: green}
