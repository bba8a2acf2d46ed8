# funnel; chain gaps (m): 0.28 0.24 0.48 0.19 0.46 0.41 1.06 0.27 0.34; exit gap(s) at 7; colours free
name: corridor-02
label: corridor
robot: {x: 0.000, y: 0.000, theta_deg: 90.000}
obstacles:
  - {x: -0.740, y: 0.020, color: red}
  - {x: -0.914, y: 0.679, color: green}
  - {x: -1.088, y: 1.299, color: yellow}
  - {x: -1.314, y: 2.154, color: red}
  - {x: -1.311, y: 2.741, color: yellow}
  - {x: -0.458, y: 2.848, color: green}
  - {x: 0.346, y: 2.794, color: red}
  - {x: 0.649, y: 1.368, color: yellow}
  - {x: 0.820, y: 0.725, color: green}
  - {x: 1.009, y: 0.007, color: yellow}
