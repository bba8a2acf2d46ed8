# straight; chain gaps (m): 0.22 0.98 0.18 0.50 0.35 0.53 0.13 0.19 0.17; exit gap(s) at 2
name: corridor-21
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.709, y: 0.019, color: red}
  - {x: -0.781, y: 0.631, color: green}
  - {x: -0.738, y: 2.013, color: red}
  - {x: -0.657, y: 2.585, color: green}
  - {x: 0.244, y: 2.570, color: green}
  - {x: 0.988, y: 2.609, color: red}
  - {x: 1.057, y: 1.685, color: yellow}
  - {x: 1.110, y: 1.159, color: red}
  - {x: 1.091, y: 0.574, color: green}
  - {x: 1.086, y: 0.007, color: red}
