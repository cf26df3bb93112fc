# Default world: open field with trees and boxes spread over +-30 m, no wind.
physics_rate: 240
vehicle: f550
start:
  position: [0.0, 0.0, 2.0]
  yaw: 0.0
payload:
  model: rigid
  mass: 0.3
  cable_length: 1.0
  attach_point: [0.0, 0.0, -0.08]
world:
  ground: true
  bounds: {min: [-60, -60, -1], max: [60, 60, 80]}
  obstacles:
    - {type: tree, position: [12, 8], height: 7.0, trunk_radius: 0.2, canopy_radius: 2.0}
    - {type: tree, position: [-15, 20], height: 9.0, trunk_radius: 0.25, canopy_radius: 2.5}
    - {type: tree, position: [25, -18], height: 6.0, trunk_radius: 0.15, canopy_radius: 1.6}
    - {type: tree, position: [-22, -10], height: 8.0, trunk_radius: 0.2, canopy_radius: 2.2}
    - {type: tree, position: [5, -26], height: 5.5, trunk_radius: 0.15, canopy_radius: 1.5}
    - {type: tree, position: [28, 25], height: 10.0, trunk_radius: 0.3, canopy_radius: 3.0}
    - {type: box, position: [-6, 20], size: [4.0, 3.0, 2.5], yaw: 0.3}
    - {type: box, position: [18, -5], size: [6.0, 2.0, 3.0], yaw: -0.6}
    - {type: box, position: [-25, 5], size: [3.0, 3.0, 4.0], yaw: 0.0}
    - {type: box, position: [10, 28], size: [5.0, 4.0, 2.0], yaw: 1.1}
wind:
  steady: [0.0, 0.0, 0.0]
  gust_std: 0.0
  gust_time_constant: 2.0
sensors:
  gps: {rate: 10, noise_std: 0.0}
  euler: {rate: null, noise_std: 0.0}
  accelerometer: {rate: null, noise_std: 0.0}
  camera: {width: 160, height: 120, fov: 1.2, tilt: 0.5}
limits:
  crash_speed: 2.0            # m/s vertical at ground contact
  max_tilt: 1.396             # rad (80 deg)
