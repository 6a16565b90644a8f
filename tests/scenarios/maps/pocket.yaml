# Two obstacles closer together than the robot's circumcircle, beside the table's left edge: the
# circumcircle model has a closed pocket between them (x 200-330, y 1100-1400) that the
# rectangular robot can drive into (an evasion carried it there in the docking soak). From inside,
# the tangent graph finds no way out; the leg follower backs out the way it came.
format: tablenav-map/1
name: pocket
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 260
  max_wheel_speed_mm_s: 800
  max_wheel_accel_mm_s2: 1500
  cycle_s: 0.02
  shapes:
    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]
obstacles:
  - {name: block0, polygon: [[663, 1138], [518, 1158], [373, 1178], [268, 988], [278, 853], [403, 883], [448, 933], [683, 868]]}
  - {name: block1, polygon: [[402, 1786], [282, 1761], [247, 1751], [232, 1721], [287, 1641], [257, 1596], [362, 1606], [387, 1551]]}
goals:
  outside: [462, 1364, -169]
  inside: [316, 1318, -156]
  beyond: [897, 1702, 0]
