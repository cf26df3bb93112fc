# A hard one: a payload of 0.6 kg (29 % of the vehicle) on a 1.5 m cable, a 3 m/s wind from
# the north-east with 1 m/s gusts, a relative move and a landing.
name: hard-heavy-windy
start: [0, 0, 0]
payload: {mass: 0.6, cable_length: 1.5, model: elastic}
wind: {speed: 3.0, direction: 45, gust: 1.0}
seed: 7
waypoints:
  - {position: [0, 0, 4]}
  - {position: [14, 2, 6], heading: [20, 6]}
  - {move: [-10, 4, 0], tolerance: 0.5}
  - {position: [-4, 10, 3], heading: [0, 0]}
  - {position: [-4, 10, 0]}
