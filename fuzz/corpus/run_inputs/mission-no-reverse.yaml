# A pushing leg: never back up on the way to the far right corner.
mission:
  - {goal: stage_front}
  - {goal: far_right, no_reverse: true}
