# funnel; chain gaps (m): 0.25 0.30 0.87 0.41 0.18 0.38 0.21 0.28 0.27; exit gap(s) at 3; colours free
name: corridor-38
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.716, y: 0.001, color: red}
  - {x: -0.650, y: 0.652, color: green}
  - {x: -0.537, y: 1.340, color: red}
  - {x: -0.396, y: 2.603, color: yellow}
  - {x: 0.404, y: 2.698, color: green}
  - {x: 0.981, y: 2.721, color: red}
  - {x: 1.107, y: 1.956, color: green}
  - {x: 1.124, y: 1.343, color: green}
  - {x: 1.166, y: 0.661, color: yellow}
  - {x: 1.107, y: -0.004, color: green}
