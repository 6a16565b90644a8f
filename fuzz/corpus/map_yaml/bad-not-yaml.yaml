format: tablenav-map/1
name: bad
table: {width_mm: 3000, height_mm: 2000
robot: x
