# Head-on in the corridor (maps/corridor.yaml): the opponent comes the other way along its own
# half of the corridor at 300 mm/s and does not stop, then parks past the corridor's far end;
# the robot must keep to the other half.
opponent:
  radius_mm: 150
  speed_mm_s: 300
  start_s: 0.5
  waypoints: [[2700, 1300], [600, 1300], [600, 1700]]
