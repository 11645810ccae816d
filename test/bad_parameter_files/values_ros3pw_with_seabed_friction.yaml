# expect: integrator.method
# reason: ROS3PW is not L-stable and cannot step the stick regime of seabed friction
# A method that is not L-stable with seabed friction, whose stick regime is a stiff damper.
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
    integrator: {method: ROS3PW}
    seabed: {friction: {transverse: 0.5, axial: 0.25}}
    line:
      a1: {end_point: [12.0, 0.0, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      a2: {end_point: [-6.0, 10.392304845413264, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
      a3: {end_point: [-6.0, -10.392304845413264, 0.0], length: 20.0, masses: 4, diameter: 0.0099975, youngs_modulus: 6.369e8, mass_per_length: 0.08949}
