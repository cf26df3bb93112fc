# The hard mission with the sensors of a real small vehicle: GPS with 5 cm of noise at 10 Hz
# (RTK-class; a plain GNSS receiver's metre would not hold a 0.5 m tolerance), an attitude
# estimate with 0.003 rad of noise and an accelerometer with 0.1 m/s^2 and a small bias.
name: hard-noisy-sensors
start: [0, 0, 0]
payload: {mass: 0.6, cable_length: 1.5, model: elastic}
wind: {speed: 3.0, direction: 45, gust: 1.0}
sensors:
  gps: {rate: 10, noise_std: 0.05}
  euler: {noise_std: 0.003}
  accelerometer: {noise_std: 0.1, bias: [0.02, -0.02, 0.03]}
seed: 7
waypoints:
  - {position: [0, 0, 4]}
  - {position: [14, 2, 6], heading: [20, 6]}
  - {move: [-10, 4, 0], tolerance: 0.5}
  - {position: [-4, 10, 3], heading: [0, 0]}
  - {position: [-4, 10, 0]}
