# funnel; chain gaps (m): 0.29 0.19 0.21 0.35 0.19 0.27 0.14 0.32 1.01; exit gap(s) at 9
name: corridor-18
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.973, y: -0.006, color: red}
  - {x: -0.826, y: 0.668, color: red}
  - {x: -0.657, y: 1.237, color: yellow}
  - {x: -0.490, y: 1.819, color: red}
  - {x: -0.288, y: 2.544, color: yellow}
  - {x: 0.301, y: 2.563, color: green}
  - {x: 0.971, y: 2.486, color: green}
  - {x: 1.361, y: 2.114, color: red}
  - {x: 1.273, y: 1.399, color: yellow}
  - {x: 0.971, y: 0.017, color: yellow}
