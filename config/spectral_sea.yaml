# Spectral sea: the default mooring (the §11 buoy on three 20 m lines in 25 m of water,
# starting at static equilibrium) in a JONSWAP sea of Hs = 1 m, Tp = 6 s, gamma = 3.3,
# long-crested towards +x, as 100 linear components drawn with seed 1 (docs/model.md,
# "Spectral sea"), and a 0.1 m/s current towards +y.  No explicit components.
buoy_mooring:
  ros__parameters:
    initial_state: equilibrium
    real_time_factor: 1.0
    publish_rate: 50.0
    publish_clock: false
    world_frame: world
    buoy_frame: buoy
    water:
      density: 1025.0
      depth: 25.0
      gravity: 9.81
    seabed:
      stiffness: 1.0e4
    buoy:
      radius: 0.75
      mass: 1611.0
      added_mass: [907.0, 907.0, 907.0]
      drag_coefficient: [0.2, 0.2, 0.2]
      position: [0.0, 0.0, 16.5]          # guess for the static solve
    lines: [a1, a2, a3]
    line:
      a1:
        end_point: [12.0, 0.0, 0.0]
        length: 20.0
        masses: 10
        diameter: 0.0099975
        youngs_modulus: 6.369e8
        mass_per_length: 0.08949
        damping: 5.0
      a2:
        end_point: [-6.0, 10.392304845413264, 0.0]
        length: 20.0
        masses: 10
        diameter: 0.0099975
        youngs_modulus: 6.369e8
        mass_per_length: 0.08949
        damping: 5.0
      a3:
        end_point: [-6.0, -10.392304845413264, 0.0]
        length: 20.0
        masses: 10
        diameter: 0.0099975
        youngs_modulus: 6.369e8
        mass_per_length: 0.08949
        damping: 5.0
    waves:
      theory: airy
      ramp_time: 10.0
      spectrum:
        type: jonswap
        hs: 1.0
        tp: 6.0
        gamma: 3.3
        direction: 0.0
        spreading: 0.0
        components: 100
        seed: 1
    current: [0.0, 0.1, 0.0]
