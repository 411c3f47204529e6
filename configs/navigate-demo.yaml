title: "Closed-loop navigation: the Fig 4-18 swimmer through an S-shaped path (acoustic propulsion, magnetic steering)"
# The swimmer starts at the origin heading along -x (head first). Four waypoints make an S of about six
# body lengths (L = 200 um). Each period the controller points the field (10 mT on a 2e-9 A m^2 magnet:
# 2e-11 N m at most, the Sec 4.8 torque) so that the head turns towards the current waypoint, by at most
# 5 deg per period, and keeps the acoustic head force (4 uN) perpendicular to the desired heading.
swimmer: fig4-3.yaml
periods: 400
magnet: {moment: 2e-9 A*m^2, axis: 0 deg}
navigation:
  waypoints: [[-300 um, 0 um], [-500 um, 200 um], [-800 um, 200 um], [-1000 um, 0 um]]
  actuators: acoustic+magnetic
  acoustic_force: 4 uN
  field_strength: 10 mT
  arrival_radius: 40 um
  max_turn_rate: 5 deg
numerics: {rtol: 1e-5}
outputs: {animation: true, frames: 80}
