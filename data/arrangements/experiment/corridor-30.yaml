# funnel; chain gaps (m): 0.28 0.37 0.94 0.30 0.22 0.38 0.24 0.45 0.29; exit gap(s) at 3; colours free
name: corridor-30
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.989, y: 0.011, color: yellow}
  - {x: -1.016, y: 0.688, color: green}
  - {x: -0.991, y: 1.455, color: green}
  - {x: -1.020, y: 2.794, color: green}
  - {x: -0.321, y: 2.854, color: yellow}
  - {x: 0.299, y: 2.873, color: green}
  - {x: 0.550, y: 2.139, color: yellow}
  - {x: 0.734, y: 1.523, color: red}
  - {x: 0.939, y: 0.697, color: green}
  - {x: 1.076, y: 0.017, color: green}
