name: n
vehicle: null
