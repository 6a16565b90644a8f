# Drive with the arm closed, open it at the stage, close it again for the last leg.
mission:
  - {goal: stage_front, shape: default}
  - {goal: [1500, 1300, 90], shape: arm_open}
  - {goal: target, shape: default}
