# funnel; chain gaps (m): 0.52 0.29 0.21 0.27 0.22 0.11 0.29 0.43 0.30; colours free
name: dead_end-18
label: dead_end
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -1.113, y: -0.011, color: yellow}
  - {x: -1.333, y: 0.887, color: yellow}
  - {x: -1.405, y: 1.570, color: yellow}
  - {x: -1.525, y: 2.163, color: red}
  - {x: -0.855, y: 2.223, color: yellow}
  - {x: -0.237, y: 2.196, color: green}
  - {x: 0.271, y: 2.172, color: red}
  - {x: 0.454, y: 1.509, color: green}
  - {x: 0.623, y: 0.696, color: red}
  - {x: 0.819, y: 0.020, color: red}
