# bent; chain gaps (m): 0.25 0.46 0.36 0.19 0.40 0.28 0.96 0.21 0.33; exit gap(s) at 7; colours free
name: corridor-39
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.689, y: 0.003, color: yellow}
  - {x: -0.680, y: 0.652, color: yellow}
  - {x: -0.488, y: 1.495, color: yellow}
  - {x: -0.271, y: 2.222, color: green}
  - {x: 0.039, y: 2.729, color: green}
  - {x: 0.843, y: 2.694, color: green}
  - {x: 1.523, y: 2.630, color: green}
  - {x: 1.142, y: 1.320, color: green}
  - {x: 0.975, y: 0.737, color: yellow}
  - {x: 0.959, y: 0.009, color: yellow}
