camera:
  width: 320
  height: 240
avv:
  project_missed_candidate: false
