# A surface buoy (docs/model.md, "Surface buoys"): a 3 m discus buoy, a vertical cylinder
# of 1.5 m radius and 2 m height with its ballast 0.4 m below its centre, on three
# catenaries of 140 m of 34 mm studless chain (catalogue: 23.0 kg/m, 20.0 kg/m under
# water), anchored 110 m out in 50 m of water, in a JONSWAP sea of 1.5 m significant
# height and 7 s peak period and a 0.2 m/s current.  The buoy floats: the static solve
# finds its draft and heel with the lines' pull (0.95 m, 0.4 degrees: `buoy-mooring-sim
# equilibrium` reports them under "afloat"), and it rides the waves, its buoyancy, fluid
# inertia, drag and added mass those of its wetted part.  About 60 % of each chain lies
# on the seabed at rest.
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
      depth: 50.0
      gravity: 9.81
    seabed:
      stiffness: 1.0e5      # N/m per lumped mass: a 6.7 m chain mass (1.3 kN under water)
      damping: 2.0e3        # rests 13 mm deep; a quarter of the critical 2 sqrt(k_E m)
    buoy:
      shape: cylinder
      radius: 1.5
      height: 2.0
      shape_offset: [0.0, 0.0, 0.4]     # G 0.4 m below the hull's centre (ballast)
      mass: 3000.0
      drag_coefficient: [1.0, 1.0, 1.0]
      position: [0.0, 0.0, 50.4]        # guess for the static solve: G at its draft
    lines: [c1, c2, c3]
    line:
      c1:
        type: studless_chain
        nominal_diameter: 0.034
        attachment: [1.5, 0.0, -0.6]
        end_point: [111.5, 0.0, 0.0]
        length: 140.0
        masses: 20
        damping: 2.0e3      # N s/m per segment: structural damping of the chain
      c2:
        type: studless_chain
        nominal_diameter: 0.034
        attachment: [-0.75, 1.299038105676658, -0.6]
        end_point: [-55.75, 96.56183252196492, 0.0]
        length: 140.0
        masses: 20
        damping: 2.0e3
      c3:
        type: studless_chain
        nominal_diameter: 0.034
        attachment: [-0.75, -1.299038105676658, -0.6]
        end_point: [-55.75, -96.56183252196492, 0.0]
        length: 140.0
        masses: 20
        damping: 2.0e3
    waves:
      theory: airy
      ramp_time: 10.0
      spectrum:
        type: jonswap
        hs: 1.5
        tp: 7.0
        gamma: 3.3
        direction: 0.0
        spreading: 0.0
        components: 50
        seed: 1
    current: [0.2, 0.0, 0.0]
