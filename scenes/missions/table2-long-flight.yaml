# The chapter's first test flight (Table 2): flying around the environment with a free
# payload. Targets and heading points exactly as the chapter's command sequence.
name: table2-long-flight
start: [0, 0, 0]
payload: {mass: 0.3, cable_length: 1.0, model: elastic}
waypoints:
  - {position: [-15, 15, 3], heading: [-17, 11]}
  - {position: [-7, 10, 10], heading: [-17, 11]}
  - {position: [7, 10, 10], heading: [-3, 2]}
  - {position: [2, -3.5, 10], heading: [-3, 2]}
  - {position: [2, -3.5, 0], heading: [-3, 2]}
