# Smoke test: take off, hop 3 m east, land. About 25 s of flight.
name: smoke
start: [0, 0, 0]
payload: {mass: 0.3, cable_length: 1.0, model: elastic}
waypoints:
  - position: [0, 0, 2]
  - position: [3, 0, 2]
  - position: [3, 0, 0]
