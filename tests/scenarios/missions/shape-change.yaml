# Drive with the arm closed, open it at the stage, close it again for the last leg.
mission:
  - {goal: stage_front, shape: default}
  - {goal: [1500, 1280, 90], shape: arm_open}   # the arm 20 mm short of the stage
  - {goal: target, shape: default}
