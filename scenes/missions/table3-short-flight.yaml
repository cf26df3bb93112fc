# The chapter's second test flight (Table 3): short moves with a free payload. The chapter
# starts it where the first left off; here it takes off from the origin first.
name: table3-short-flight
start: [0, 0, 0]
payload: {mass: 0.3, cable_length: 1.0, model: elastic}
waypoints:
  - {position: [-20, 18, 3], heading: [-18, 23]}
  - {position: [-18, 18, 3], heading: [-10, 18]}
  - {position: [-23, 22, 5], heading: [-10, 18]}
