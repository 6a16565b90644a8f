# Two U-shaped traps one behind the other, both opening towards the start: a local planner
# stalls in the first pocket; the way round each is a 500-600 mm gap along an edge.
format: tablenav-map/1
name: double-utrap
table: {width_mm: 3000, height_mm: 2000}
robot:
  wheel_base_mm: 260
  max_wheel_speed_mm_s: 800
  max_wheel_accel_mm_s2: 1500
  cycle_s: 0.02
  shapes:
    default: [[-100, -140], [140, -140], [140, 140], [-100, 140]]
obstacles:
  - name: trap_near
    polygon: [[900, 600], [1400, 600], [1400, 1400], [900, 1400], [900, 1320], [1320, 1320],
              [1320, 680], [900, 680]]
  - name: trap_far
    polygon: [[1900, 500], [2400, 500], [2400, 1500], [1900, 1500], [1900, 1420], [2320, 1420],
              [2320, 580], [1900, 580]]
goals:
  start: [400, 1000, 0]
  target: [2700, 1000, 0]
