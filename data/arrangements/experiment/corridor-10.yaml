# funnel; chain gaps (m): 0.49 0.89 0.36 0.45 0.41 0.25 0.30 0.32 0.41; exit gap(s) at 2; colours free
name: corridor-10
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.779, y: 0.007, color: yellow}
  - {x: -0.959, y: 0.876, color: green}
  - {x: -1.296, y: 2.117, color: green}
  - {x: -0.533, y: 2.128, color: green}
  - {x: 0.314, y: 2.143, color: green}
  - {x: 1.123, y: 2.163, color: red}
  - {x: 1.772, y: 2.097, color: green}
  - {x: 1.548, y: 1.435, color: yellow}
  - {x: 1.282, y: 0.771, color: yellow}
  - {x: 1.042, y: -0.004, color: yellow}
