camera:
  width: 320
  height: 240
