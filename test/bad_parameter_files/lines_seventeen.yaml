# expect: lines
# reason: at most 16 lines
# Seventeen lines: one more than the documented maximum.
buoy_mooring:
  ros__parameters:
    initial_state: equilibrium
    water: {density: 1025.0, depth: 25.0, gravity: 9.81}
    buoy:
      radius: 0.75
      mass: 1611.0
      position: [0.0, 0.0, 16.5]
    lines: [l0, l1, l2, l3, l4, l5, l6, l7, l8, l9, l10, l11, l12, l13, l14, l15, l16]
    waves: {theory: stokes2, components: [0.3, 6.0, 0.0, 0.0]}
    current: [0.0, 0.1, 0.0]
    line:
      l0: {end_point: [-12.0, 0.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l1: {end_point: [12.0, 0.5, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l2: {end_point: [-12.0, 1.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l3: {end_point: [12.0, 1.5, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l4: {end_point: [-12.0, 2.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l5: {end_point: [12.0, 2.5, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l6: {end_point: [-12.0, 3.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l7: {end_point: [12.0, 3.5, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l8: {end_point: [-12.0, 4.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l9: {end_point: [12.0, 4.5, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l10: {end_point: [-12.0, 5.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l11: {end_point: [12.0, 5.5, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l12: {end_point: [-12.0, 6.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l13: {end_point: [12.0, 6.5, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l14: {end_point: [-12.0, 7.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l15: {end_point: [12.0, 7.5, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      l16: {end_point: [-12.0, 8.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
