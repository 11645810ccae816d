# expect: line.a1.section.rope.slack_damping
# reason: a key of the line, not of its sections: set line.a1.slack_damping
# A key of the whole line (MoorDyn's damping of slack segments) given to one section.
buoy_mooring:
  ros__parameters:
    initial_state: equilibrium
    water: {density: 1025.0, depth: 25.0, gravity: 9.81}
    buoy:
      radius: 0.75
      mass: 1611.0
      position: [0.0, 0.0, 16.5]
    lines: [a1, a2, a3]
    waves: {theory: stokes2, components: [0.3, 6.0, 0.0, 0.0]}
    current: [0.0, 0.1, 0.0]
    line:
      a1:
        end_point: [12.0, 0.0, 0.0]
        sections: [rope, chain]
        section:
          rope: {length: 10.0, segments: 2, type: polyester, nominal_diameter: 0.04, slack_damping: true}
          chain: {length: 10.0, segments: 3, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
        bodies: [clump]
        body:
          clump: {arclength: 15.0, mass: 2.0, volume: 0.0003}
      a2: {end_point: [-6.0, 10.392304845413264, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      a3: {end_point: [-6.0, -10.392304845413264, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
