name: n
vehicle:
  radius_m: ~
