# Embedded default configuration: the paper's spatial case (Yu & Mao 2017, Sec. 4), shortened
# to run through every stage in a few minutes on 2 cores: a tractor and a trailer at 250 km/h
# over the three 32 m spans of the 3D bridge (girders in vertical and lateral bending and
# torsion, bearings, piers; the track at e = 2.5 m), the 38-DOF vehicles on two 3D rails with
# the random wheel/rail contact (LMA on CHN60, Hertz and Kalker), all four irregularity
# components. The paper's full case is config/paper.yaml; the planar (vertical) model's
# default is config/planar.yaml over this file. SI units throughout.
# Every key is documented in workflow/schemas/config.schema.yaml.

study:
  name: default
  results: results
  seed: 20170415

points:
  n_points: 401                 # NTM good-lattice points for PDEM (prime: every Korobov vector is a
                                # candidate); the lateral forces need them (docs/verification.md,
                                # "The default run": 101 or 211 points put their std 30 % off)
  lattice: adapted              # generating vector that integrates the run's irregularity best
  n_candidates: 0               # random candidates besides every Korobov vector: none needed for a prime
                                # count; the centred L2 discrepancy
  score_filters:                # hardly predicts that error (see ttbpdem.points)
    - {window: 0.0, derivative: 0}    # the profile
    - {window: 20.0, derivative: 0}   # 20 m moving average: what a car body follows
    - {window: 0.0, derivative: 2}    # curvature: what the wheel/rail force follows
  score_dx: 1.0
  generator_criterion: centered_l2
  cell_centred: true
  cell_topology: torus
  voronoi_samples: 200000
  mcm:
    n_samples: 400
    method: random

irregularity:
  spectrum: chinese_high_speed  # German low interference at 250 km/h throws some samples onto the
                                # flange, where the contact iteration fails (docs/models.md, Flange impacts)
  components: [vertical_profile, cross_level, alignment, gauge]
  n_harmonics: 2                # cosines per component: dims = 2 * n_harmonics * n_components = 16
  band: [0.04, 3.14]            # rad/m
  partition: logarithmic        # equal-ratio sub-intervals: near-Gaussian samples (excess kurtosis -0.4 against 2.4 for uniform, N = 8)
  dx: 0.25
  half_gauge: 0.7475            # b0 of Eq. (33), m
  modulation:
    enabled: true
    rate: 0.7
    transition_length: 10.0

train:
  speed_kmh: 250.0
  composition: [tractor, trailer]   # the paper's 8 cars: config/paper.yaml
  vehicle_types:                # Table 2; every k and c per side (planar model: 2 k1z per axle, 2 k2z per bogie)
    tractor:
      {Mc: 48000.0, Jcx: 115000.0, Jcy: 2.7e+6, Jcz: 2.7e+6, Mt: 3200.0, Jtx: 3200.0, Jty: 6800.0,
       Jtz: 7200.0, mw: 2400.0, Jwx: 1200.0, Jwz: 1200.0,
       k1x: 9.0e+6, k1y: 1.04e+6, k1z: 3.0e+6, k2x: 2.4e+5, k2y: 4.0e+5, k2z: 4.8e+5,
       c1x: 5.0e+4, c1y: 5.0e+4, c1z: 3.0e+4, c2x: 6.0e+4, c2y: 6.0e+4, c2z: 3.0e+4,
       L: 24.775, Lc: 8.6875, Lt: 1.25, b0: 0.748, b1: 1.0, b2: 0.95, b3: 1.0, b4: 0.95,
       h1: 0.8, h2: 0.3, h3: -0.05, Rw0: 0.46}
    trailer:
      {Mc: 44000.0, Jcx: 100000.0, Jcy: 2.7e+6, Jcz: 2.7e+6, Mt: 2400.0, Jtx: 2400.0, Jty: 6800.0,
       Jtz: 7200.0, mw: 2400.0, Jwx: 1200.0, Jwz: 1200.0,
       k1x: 1.5e+7, k1y: 7.0e+5, k1z: 5.0e+6, k2x: 2.8e+5, k2y: 3.0e+5, k2z: 5.6e+5,
       c1x: 0.0, c1y: 5.0e+4, c1z: 3.0e+4, c2x: 1.2e+5, c2y: 6.0e+4, c2z: 2.5e+4,
       L: 24.775, Lc: 8.6875, Lt: 1.25, b0: 0.748, b1: 1.0, b2: 0.95, b3: 1.0, b4: 0.95,
       h1: 0.8, h2: 0.2, h3: 0.1, Rw0: 0.46}

track:
  rail: {E: 2.06e+11, I: 3.217e-5, mass_per_length: 60.64}   # per rail, CHN60 (planar model: 2 x)
  support_spacing: 0.625
  rail_elements_per_bay: 1
  fastener: {stiffness: 6.0e+7, damping: 4.77e+4}              # per rail and support
  layers:                                                     # top to bottom, per rail and support
    - {name: slab, mass: 398.0, stiffness: 1.0e+9, damping: 8.3e+4}
  margin: 20.0
  # bridge:                     # the supports at 0 <= x <= n_spans * span_length (ends included) get
  #   fastener: {stiffness: 7.8e+7, damping: 5.0e+4}    # only the keys that differ (merged)
  #   layers:                   # replaces the whole list on the bridge, e.g. ballast on the deck
  #     - {name: sleeper, mass: 125.5, stiffness: 1.8e+8, damping: 5.88e+4}   # spring: ballast
  #     - {name: ballast, mass: 405.7, stiffness: 6.5e+7, damping: 3.1e+4}    # spring: on the deck

bridge:
  n_spans: 3
  span_length: 32.0
  E: 3.45e+10
  I: 10.95
  mass_per_length: 36287.0      # whole deck: girder + track + secondary dead load (f1 = 4.95 Hz); the girder
                                # beams carry it less the modelled track, 1394.9 kg/m (ttbpdem show-config)
  damping_ratio: 0.05
  elements_per_span: 16
  spatial:                      # 3D girders, bearings, piers (ttbpdem.bridge3d; paper Sec. 2.4, Figs. 7, 9)
    enabled: true               # the spatial model's track on this bridge (false: on the vertical girders)
    mid_section: {A: 8.89, Iy: 10.95, Iz: 85.90, GIt: 2.898e+11}    # Fig. 9 section 2-2: m2, m4, m4, G It N m2
    end_section: {A: 12.95, Iy: 15.23, Iz: 99.45, GIt: 3.456e+11}   # Fig. 9 section 1-1, at the supports
    taper_length: 16.0          # m: end to mid section linearly over this length from each support
    density: 2500.0             # kg/m3 (22.2 t/m at the mid section); the rest of mass_per_length on the axis
    radius_of_gyration: 3.5     # m, of that rest about the axis (12 m deck / sqrt(12); assumed)
    track_eccentricity: 2.5     # m, e: track centre from the girder axis (Table 2)
    rail_height: 1.8            # m, h: rail level above the girder centroid (Table 2)
    rayleigh_modes: [1, 5]      # bridge modes given damping_ratio (Table 1's first and first vertical)
    bearing:                    # two per girder end; stiffnesses per bearing (not in the paper: see the schema)
      depth: 0.0                # m below the centroid (0: springs at the axis, as Fig. 7; geometric ~1.9)
      half_spacing: 2.2         # m, lateral offset of each bearing
      vertical_stiffness: 1.0e+11   # kbbz, N/m
      vertical_damping: 0.0         # cbbz, N s/m
      lateral_stiffness: 4.3e+8     # kbby, N/m
      lateral_damping: 0.0          # cbby, N s/m
      longitudinal_stiffness: 1.0e+11   # N/m (fixed)
      longitudinal_damping: 0.0
      sliding_end: none         # none | left | right: that end's bearings slide along the bridge
    pier:                       # Fig. 9 section; height not in the paper (15 m: Table 1's first mode)
      rigid: false              # true: bearings on the ground (the paper's single-beam model, Sec. 4.2)
      abutments: false          # true: end supports on the ground, piers under the intermediate ones
      height: 15.0              # m, foundation to bearings
      elements: 4
      E: 3.15e+10               # Pa
      A: 7.60                   # m2
      Iy: 13.45                 # m4, longitudinal sway
      Ix: 35.17                 # m4, lateral sway
      GIt: 2.4553e+11           # N m2
      density: 2500.0           # kg/m3
      foundation:               # at each pier's base (not in the paper: a stiff pile group)
        horizontal_stiffness: 5.0e+10         # kbpy, N/m, both horizontal directions
        horizontal_damping: 0.0               # cbpy, N s/m
        vertical_stiffness: 5.0e+11           # kbpz, N/m
        vertical_damping: 0.0                 # cbpz, N s/m
        lateral_rocking_stiffness: 1.0e+13    # N m/rad, about x
        longitudinal_rocking_stiffness: 1.0e+13   # N m/rad, about y
        torsional_stiffness: 1.0e+13          # N m/rad, about z

simulation:
  model: spatial                # or planar (config/planar.yaml): 10-DOF vehicles on one vertical rail
  solver: fast                  # or exact, the reference: docs/performance.md, "The fast solver"
  dt: 1.0e-3
  output_every: 5
  start_before_bridge: 30.0
  exit_margin: 0.0
  contact_tolerance: 1.0e-6     # 0.16 N on a 157 kN axle: two contact iterations a step, not three
  max_iterations: 50
  gravity: 9.81
  contact: hertz                # planar model: or rigid, the wheels follow the rail

contact:
  wheel_profile: lma
  rail_profile: chn60
  # null: the profile pair's nominal geometry (src/ttbpdem/data/profiles/nominal_geometry.yaml,
  # with sources): lma 1.353 m back-to-back, s1002 1.360; chn60 and uic60 1.435 m gauge at 1:40
  rail_cant: null
  gauge: null
  back_to_back: null
  nominal_rolling_radius: 0.46
  lateral_shift: {min: -0.012, max: 0.012, step: 5.0e-5}
  yaw: [0.0]
  hertz_formula: paper_lm
  young_modulus: 2.06e+11
  poisson_ratio: 0.3
  kalker_poisson: 0.25
  saturation: {enabled: false, friction: 0.3}
  two_point_gap: 1.0e-4
  conicity_amplitudes: [0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.007, 0.008, 0.009, 0.010]

deterministic:
  n_modes: 16                   # lowest track-bridge frequencies in deterministic.nc (ttbpdem modes;
                                # 16 reach the deck's first longitudinal mode, Table 1's fifth)

summary:                        # results/summary.csv: the paper's Section 4 numbers beside ours
  enabled: true                 # (ttbpdem.summary; config/paper.yaml adds the German spectrum's run)

speed_sweep:                    # smooth track, dynamic coefficient against speed (Fig. 19)
  speeds_kmh: [150, 200, 250, 300]

responses:                      # analysed by pdem, mcm and compare; the name is the file name
  carbody2_displacement: {variable: carbody_vertical_displacement, vehicle: 2}
  span1_deflection: {variable: bridge_midspan_deflection, span: 1}
  span1_acceleration:           # limits: failure probabilities in reliability.nc (m s-2 here)
    variable: bridge_midspan_acceleration
    span: 1
    limits:
      en1990_ballastless:       # the default track is a slab track; ballasted: 3.5 (ballasted-track.yaml)
        value: 5.0
        kind: abs
        description: "EN 1990:2002/A1:2005 Annex A2, A2.4.4.2.1(4): peak deck acceleration, direct fastened track, 5 m s-2"
  carbody2_acceleration:
    variable: carbody_vertical_acceleration
    vehicle: 2
    limits:
      comfort_very_good: {value: 1.0, kind: abs, description: "EN 1990 A2.4.4.3.2, Table A2.9: vertical car-body acceleration b_v, very good comfort"}
      comfort_good: {value: 1.3, kind: abs, description: "EN 1990 A2.4.4.3.2, Table A2.9: b_v, good comfort"}
      comfort_acceptable: {value: 2.0, kind: abs, description: "EN 1990 A2.4.4.3.2, Table A2.9: b_v, acceptable comfort"}
  carbody2_lateral_acceleration: {variable: carbody_lateral_acceleration, vehicle: 2}
  wheel1_left_lateral_force: {variable: wheel_rail_lateral_force, vehicle: 1, wheelset: 1, side: left}
  wheel1_left_contact_position: {variable: contact_position_on_rail, vehicle: 1, wheelset: 1, side: left}
  wheel1_left_derailment:
    variable: derailment_coefficient
    vehicle: 1
    wheelset: 1
    side: left
    limits:
      derailment_0.8: {value: 0.8, kind: max, description: "derailment coefficient Q/P <= 0.8 (EN 14363 (Y/Q) limit; GB 5599 / TB 10621 high-speed limit)"}
  wheel1_left_unloading:
    variable: wheel_unloading_ratio
    vehicle: 1
    wheelset: 1
    side: left
    limits:
      unloading_0.6: {value: 0.6, kind: max, description: "wheel unloading dQ/Q0 <= 0.6 (EN 14363; GB 5599 allowable limit)"}
  wheelset1_lateral: {variable: wheelset_lateral_displacement, vehicle: 1, wheelset: 1}

pdem:
  n_cells: 300
  grid_margin: 0.1
  limiter: superbee             # least numerical diffusion: span acceleration std 2.8 % off (van Leer 8.4 %)
  cfl: 0.9
  extreme_cells: 200
  frame: comoving

mcm:
  kde_bandwidth: scott

dask:
  batch_size: 401               # few large batches: each Dask start-up and model build costs seconds
  scheduler_address: null
