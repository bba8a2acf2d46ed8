# funnel; chain gaps (m): 0.19 1.00 0.10 0.48 0.24 0.34 0.21 0.48 0.37; exit gap(s) at 2; colours free
name: corridor-34
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.063, y: 0.008, color: red}
  - {x: -1.093, y: 0.602, color: yellow}
  - {x: -1.002, y: 2.001, color: red}
  - {x: -0.508, y: 2.100, color: red}
  - {x: 0.369, y: 2.142, color: green}
  - {x: 1.012, y: 2.125, color: yellow}
  - {x: 1.754, y: 2.154, color: green}
  - {x: 1.596, y: 1.564, color: red}
  - {x: 1.317, y: 0.728, color: yellow}
  - {x: 1.075, y: -0.006, color: green}
