# funnel; chain gaps (m): 0.15 0.49 0.13 0.19 1.00 0.48 0.12 0.39 0.33; exit gap(s) at 5
name: corridor-22
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.877, y: 0.017, color: green}
  - {x: -1.003, y: 0.549, color: red}
  - {x: -1.289, y: 1.393, color: yellow}
  - {x: -1.305, y: 1.918, color: red}
  - {x: -0.718, y: 1.919, color: red}
  - {x: 0.680, y: 1.939, color: yellow}
  - {x: 1.558, y: 1.954, color: red}
  - {x: 1.532, y: 1.430, color: yellow}
  - {x: 1.303, y: 0.669, color: green}
  - {x: 1.022, y: -0.005, color: yellow}
