# expect: buoy.height
# reason: does not fit
# A spar 30 m tall in 25 m of water.
buoy_mooring:
  ros__parameters:
    initial_state: equilibrium
    water: {density: 1025.0, depth: 25.0, gravity: 9.81}
    buoy: {shape: cylinder, radius: 0.5, height: 30.0, mass: 5000.0, position: [0.0, 0.0, 16.5]}
    lines: [a1, a2, a3]
    current: [0.0, 0.0, 0.0]
    line:
      a1: {end_point: [12.0, 0.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      a2: {end_point: [-6.0, 10.392304845413264, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      a3: {end_point: [-6.0, -10.392304845413264, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
