# offset; chain gaps (m): 0.27 0.35 1.01 0.18 0.47 0.22 0.31 0.38 0.26; exit gap(s) at 3; colours free
name: corridor-32
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.718, y: -0.013, color: green}
  - {x: -0.690, y: 0.654, color: green}
  - {x: -0.242, y: 1.258, color: red}
  - {x: -0.050, y: 2.651, color: green}
  - {x: 0.534, y: 2.640, color: yellow}
  - {x: 1.402, y: 2.638, color: red}
  - {x: 1.488, y: 2.019, color: green}
  - {x: 1.357, y: 1.318, color: red}
  - {x: 0.988, y: 0.635, color: green}
  - {x: 0.843, y: -0.006, color: green}
