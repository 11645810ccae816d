# expect: buoy.mass
# reason: would sink
# A buoy without lines heavier than the water it displaces: nothing holds it up.
buoy_mooring:
  ros__parameters:
    initial_state: equilibrium
    water: {density: 1025.0, depth: 25.0, gravity: 9.81}
    buoy: {shape: cylinder, radius: 1.0, height: 1.0, mass: 3300.0, position: [0.0, 0.0, 25.0]}
    lines: []
