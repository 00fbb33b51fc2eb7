$schema: "https://json-schema.org/draft/2020-12/schema"
title: ttbpdem configuration
description: >
  Configuration of the train-track-bridge PDEM pipeline. SI units throughout (m, s, kg, N,
  rad) unless a key says otherwise. Validated by Snakemake and by ttbpdem.config.load_config.
  Files given over a base file merge into it mapping by mapping (so "limits: {}" keeps the
  base file's limits); lists and values replace. A null where a key takes no null unsets
  the key, clearing what a base file gave it: the key's default applies ("limits: null" is
  no limit, "vehicle_types: {trailer: null}" drops that vehicle type, "bridge: null" is
  the default bridge).
type: object
additionalProperties: false
definitions:
  positive: {type: number, exclusiveMinimum: 0}
  nonnegative: {type: number, minimum: 0}
  count: {type: integer, minimum: 1}
  girder_section:
    type: object
    additionalProperties: false
    required: [A, Iy, Iz, GIt]
    description: "a girder cross-section of Fig. 9 (Yu & Mao 2017). Its torsion 'It = 289.8 G.Pa.m4' is read as the rigidity G It in GPa m4: It in m4 would exceed the polar moment Iy + Iz, which no torsion constant can"
    properties:
      A: {$ref: "#/definitions/positive", description: "area, m2"}
      Iy: {$ref: "#/definitions/positive", description: "second moment for vertical bending, m4"}
      Iz: {$ref: "#/definitions/positive", description: "second moment for lateral bending, m4"}
      GIt: {$ref: "#/definitions/positive", description: "torsional rigidity G It, N m2"}
  speed:
    type: number
    exclusiveMinimum: 0
    maximum: 600
    description: "train speed, km/h; at most 600, above the wheel-on-rail speed record (574.8 km/h, TGV V150, 2007): no data checks the models' wheel/rail contact, irregularity spectra or vehicles beyond it (5000 km/h ran and gave 525 kN wheel forces). The models themselves take any speed > 0 (the moving-force verification runs at 1080 km/h)"
  vehicle_type:
    type: object
    additionalProperties: false
    description: "A vehicle type, symbols of Yu & Mao (2017) Table 2. Every spring and damper (k*, c*) is per side of the vehicle: the planar model lumps both sides, 2 k1z and 2 c1z per axle (wheelset), 2 k2z and 2 c2z per bogie; the spatial model puts one on each side (ttbpdem show-config prints the totals per axle and bogie)."
    required: [Mc, Jcy, Mt, Jty, mw, k1z, c1z, k2z, c2z, L, Lc, Lt, Rw0]
    properties:
      Mc: {$ref: "#/definitions/positive", description: "car body mass, kg"}
      Jcx: {$ref: "#/definitions/positive", description: "car body roll inertia, kg m2"}
      Jcy: {$ref: "#/definitions/positive", description: "car body pitch inertia, kg m2"}
      Jcz: {$ref: "#/definitions/positive", description: "car body yaw inertia, kg m2"}
      Mt: {$ref: "#/definitions/positive", description: "bogie frame mass, kg"}
      Jtx: {$ref: "#/definitions/positive", description: "bogie roll inertia, kg m2"}
      Jty: {$ref: "#/definitions/positive", description: "bogie pitch inertia, kg m2"}
      Jtz: {$ref: "#/definitions/positive", description: "bogie yaw inertia, kg m2"}
      mw: {$ref: "#/definitions/positive", description: "wheelset mass, kg"}
      Jwx: {$ref: "#/definitions/positive", description: "wheelset roll inertia, kg m2"}
      Jwz: {$ref: "#/definitions/positive", description: "wheelset yaw inertia, kg m2"}
      k1x: {$ref: "#/definitions/nonnegative", description: "primary longitudinal stiffness per side, N/m"}
      k1y: {$ref: "#/definitions/nonnegative", description: "primary lateral stiffness per side, N/m"}
      k1z: {$ref: "#/definitions/positive", description: "primary vertical stiffness per side (of one wheelset), N/m; the planar model's per axle is 2 k1z"}
      k2x: {$ref: "#/definitions/nonnegative", description: "secondary longitudinal stiffness per side, N/m"}
      k2y: {$ref: "#/definitions/nonnegative", description: "secondary lateral stiffness per side, N/m"}
      k2z: {$ref: "#/definitions/positive", description: "secondary vertical stiffness per side (of one bogie), N/m; the planar model's per bogie is 2 k2z"}
      c1x: {$ref: "#/definitions/nonnegative", description: "primary longitudinal damping per side, N s/m"}
      c1y: {$ref: "#/definitions/nonnegative", description: "primary lateral damping per side, N s/m"}
      c1z: {$ref: "#/definitions/nonnegative", description: "primary vertical damping per side (of one wheelset), N s/m; the planar model's per axle is 2 c1z"}
      c2x: {$ref: "#/definitions/nonnegative", description: "secondary longitudinal damping per side, N s/m"}
      c2y: {$ref: "#/definitions/nonnegative", description: "secondary lateral damping per side, N s/m"}
      c2z: {$ref: "#/definitions/nonnegative", description: "secondary vertical damping per side (of one bogie), N s/m; the planar model's per bogie is 2 c2z"}
      L: {$ref: "#/definitions/positive", description: "vehicle length over couplers, m"}
      Lc: {$ref: "#/definitions/positive", description: "half distance between bogie centres, m"}
      Lt: {$ref: "#/definitions/positive", description: "half axle base, m"}
      front_overhang: {type: [number, "null"], minimum: 0, description: "distance from the vehicle's front end (coupler face, or the nose tip of a leading car) to the centre of its front bogie, m; with rear_overhang, front_overhang + 2 Lc + rear_overhang = L, so either one fixes the other (both given: they must add up within 1 mm). Absent or null with rear_overhang also absent: symmetric, (L - 2 Lc) / 2. At least Lt. A train reversed at its rear end (e.g. the rear end car of a multiple unit) is its own type with the overhangs swapped"}
      rear_overhang: {type: [number, "null"], minimum: 0, description: "distance from the centre of the vehicle's rear bogie to its rear end, m; see front_overhang"}
      b0: {$ref: "#/definitions/positive", description: "half distance of the contact points, m"}
      b1: {$ref: "#/definitions/positive", description: "half span of the secondary vertical suspension, m"}
      b2: {$ref: "#/definitions/positive", description: "half span of the primary vertical suspension, m"}
      b3: {$ref: "#/definitions/positive", description: "half span of the secondary lateral suspension, m"}
      b4: {$ref: "#/definitions/positive", description: "half span of the primary lateral suspension, m"}
      h1: {type: number, description: "car body centre above the secondary suspension, m"}
      h2: {type: number, description: "secondary suspension above the bogie centre, m"}
      h3: {type: number, description: "bogie centre above the wheelset centre, m"}
      Rw0: {$ref: "#/definitions/positive", description: "nominal rolling radius, m: the planar model's Hertz constant (Eq. 2); the spatial model's wheels all roll on contact.nominal_rolling_radius (its contact table), which Rw0 must equal there"}
  layer:
    type: object
    additionalProperties: false
    required: [name, mass, stiffness, damping]
    properties:
      name: {type: string, description: "layer name (slab, sleeper, ballast, ...)"}
      mass: {$ref: "#/definitions/positive", description: "mass per rail and support, kg (half a sleeper, half the slab under one support); the planar model's per support is 2 x"}
      stiffness: {$ref: "#/definitions/positive", description: "spring below the layer per rail and support, N/m; the planar model's per support is 2 x"}
      damping: {$ref: "#/definitions/nonnegative", description: "damper below the layer per rail and support, N s/m; the planar model's per support is 2 x"}
      lateral_stiffness: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "spatial model: lateral spring below the layer per rail and support, N/m; null: the layer does not move laterally (the slab of a slab track, held by its bosses)"}
      lateral_damping: {$ref: "#/definitions/nonnegative", default: 0.0, description: "spatial model: lateral damper below the layer per rail and support, N s/m"}

properties:
  study:
    type: object
    additionalProperties: false
    default: {}
    properties:
      name: {type: string, default: default, description: "name of the study (report titles)"}
      results: {type: string, minLength: 1, default: results, description: "output folder (not empty: '' would put the outputs at the file-system root)"}
      seed: {type: integer, minimum: 0, default: 20170415, description: "root seed of every random draw"}

  points:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_points:
        type: integer
        minimum: 3
        default: 401
        description: "number of NTM good lattice points (PDEM representative points)"
      lattice:
        enum: [adapted, korobov, cbc]
        default: adapted
        description: "generating vector of the good lattice points: 'adapted' = the Korobov or random candidate that integrates the run's SHF irregularity best (mean and variance along the track); 'korobov' / 'cbc' = lowest discrepancy (generator_criterion) in Korobov form / component by component"
      n_candidates:
        type: integer
        minimum: 0
        default: 256
        description: "random generating vectors tried by lattice: adapted (besides every admissible Korobov vector)"
      score_filters:
        type: array
        minItems: 1
        default: [{window: 0.0, derivative: 0}, {window: 20.0, derivative: 0}, {window: 0.0, derivative: 2}]
        description: "filtered irregularities whose mean and variance along the track the adapted lattice must integrate: the raw profile, a 20 m moving average (car-body wavelengths) and the curvature (wheel/rail force)"
        items:
          type: object
          additionalProperties: false
          required: [window, derivative]
          properties:
            window: {type: number, minimum: 0, description: "moving-average length, m (0: none)"}
            derivative: {type: integer, minimum: 0, maximum: 4, description: "order of the derivative along the track"}
      score_dx:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: "track-position step (m) of the adapted lattice's score"
      generator_criterion:
        enum: [centered_l2, wrap_around_l2, mixture_l2, l2_star]
        default: centered_l2
        description: "discrepancy minimised by lattice: korobov or cbc (and reported for every lattice)"
      cell_centred: {type: boolean, default: true, description: "use frac((2 q h_j - 1) / 2n)"}
      cell_topology:
        enum: [torus, cube]
        default: torus
        description: "space of the Voronoi cells: the unit torus (a rank-1 lattice's cells are all congruent there) or the open cube"
      voronoi_samples:
        type: integer
        minimum: 1000
        default: 200000
        description: "auxiliary uniform sample size for the Voronoi-cell probabilities (estimated in the cube; on the torus they are exactly 1/n and the estimate is a check)"
      mcm:
        type: object
        additionalProperties: false
        default: {}
        properties:
          n_samples: {type: integer, minimum: 2, default: 1000, description: "Monte Carlo samples"}
          method: {enum: [random, sobol], default: random, description: "pseudo-random or scrambled Sobol'"}

  irregularity:
    type: object
    additionalProperties: false
    default: {}
    properties:
      spectrum:
        enum: [german_low_interference, german_high_interference, chinese_high_speed,
               fra_class_4, fra_class_5, fra_class_6]
        default: german_low_interference
        description: "track irregularity spectrum"
      components:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [vertical_profile, cross_level, alignment, gauge]}
        default: [vertical_profile, cross_level]
        description: "random components; the point dimension is 2 * n_harmonics * len(components)"
      n_harmonics: {type: integer, minimum: 1, default: 4, description: "cosines per component (N of Eq. 34)"}
      band:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/definitions/positive"}
        default: [0.04, 3.14]
        description: "spatial angular frequency band [low, high], rad/m, low < high"
      partition: {enum: [uniform, logarithmic], default: logarithmic, description: "sub-interval partition of the band"}
      dx: {$ref: "#/definitions/positive", default: 0.25, description: "sampling step of the stored fields, m"}
      half_gauge: {$ref: "#/definitions/positive", default: 0.7475, description: "b0 of Eq. (33), m, for both models: the rails' vertical irregularities are c_z +- c_h b0 with c_h the cross-level angle. The German spectra give the angle, so b0 scales the rails' height difference; the Chinese and FRA spectra give the height difference dh, stored as the angle dh / (2 b0), so the rails' irregularities do not depend on b0 (only the stored cross_level angle does)"}
      modulation:
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          rate: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.7, description: "amplitude factor on the bridge"}
          transition_length: {$ref: "#/definitions/nonnegative", default: 10.0, description: "length of each half-cosine transition, m"}
          start: {type: [number, "null"], default: null, description: "start of the modulated zone, m (null: bridge start)"}
          end: {type: [number, "null"], default: null, description: "end of the modulated zone, m (null: bridge end)"}

  train:
    type: object
    additionalProperties: false
    default: {}
    required: [composition, vehicle_types]
    properties:
      speed_kmh: {$ref: "#/definitions/speed", default: 250.0}
      composition:
        type: array
        minItems: 1
        items: {type: string}
        description: "vehicle types from the front, names of train.vehicle_types"
      vehicle_types:
        type: object
        minProperties: 1
        additionalProperties: {$ref: "#/definitions/vehicle_type"}

  track:
    type: object
    additionalProperties: false
    default: {}
    description: "The track. Its values are per rail (and per support for the fastener and the layers): the planar model's one rail beam is both rails, with 2 x each value (2 E I, 2 x the mass, 2 x every spring, damper and layer mass); the spatial model has two rails with these values each. ttbpdem show-config prints the per-track totals."
    properties:
      rail:
        type: object
        additionalProperties: false
        default: {}
        properties:
          E: {$ref: "#/definitions/positive", default: 2.06e+11, description: "Young's modulus, Pa"}
          I: {$ref: "#/definitions/positive", default: 3.217e-5, description: "vertical second moment per rail, m4 (the planar model's rail beam: 2 E I)"}
          mass_per_length: {$ref: "#/definitions/positive", default: 60.64, description: "mass per metre of one rail, kg/m (the planar model's rail beam: 2 x)"}
          I_lateral: {$ref: "#/definitions/positive", default: 5.24e-6, description: "spatial model: lateral (about the vertical axis) second moment per rail, m4 (CHN60: 524 cm4)"}
          torsion_constant: {$ref: "#/definitions/positive", default: 2.4e-6, description: "spatial model: St Venant torsion constant per rail, m4 (GJ = 1.9e5 N m2 for a 60 kg/m rail with G = 7.9e10 Pa)"}
          shear_modulus: {$ref: "#/definitions/positive", default: 7.92e+10, description: "spatial model: rail shear modulus, Pa"}
          polar_inertia: {$ref: "#/definitions/positive", default: 3.741e-5, description: "spatial model: polar second moment about the torsion axis per rail, m4 (its rotary inertia is 7850 kg/m3 times this; I + I_lateral for CHN60)"}
          head_height: {$ref: "#/definitions/positive", default: 0.095, description: "spatial model: height of the rail top above the rail's torsion axis, m (CHN60: 176 mm high, centroid 81 mm above the foot)"}
      support_spacing: {$ref: "#/definitions/positive", default: 0.625, description: "fastener spacing, m"}
      rail_elements_per_bay: {type: integer, minimum: 1, default: 1, description: "rail beam elements between supports"}
      fastener:
        type: object
        additionalProperties: false
        default: {}
        properties:
          stiffness: {$ref: "#/definitions/positive", default: 6.0e+7, description: "vertical fastener (rail pad) stiffness per rail and support, N/m (the planar model's per support: 2 x)"}
          damping: {$ref: "#/definitions/nonnegative", default: 4.77e+4, description: "vertical fastener damping per rail and support, N s/m (the planar model's per support: 2 x)"}
          lateral_stiffness: {$ref: "#/definitions/positive", default: 3.0e+7, description: "spatial model: lateral fastener stiffness per rail and support, N/m (a typical value for WJ-7/WJ-8 fasteners of Chinese slab track; no measured source checked here)"}
          lateral_damping: {$ref: "#/definitions/nonnegative", default: 4.77e+4, description: "spatial model: lateral fastener damping per rail and support, N s/m (taken equal to the vertical)"}
          torsional_stiffness: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "spatial model: rail roll stiffness of a fastener, N m/rad; null: the vertical stiffness spread uniformly over the 150 mm rail foot, stiffness * 0.15^2 / 12"}
          torsional_damping: {type: [number, "null"], minimum: 0, default: null, description: "spatial model: rail roll damping of a fastener, N m s/rad; null: damping * 0.15^2 / 12"}
      layers:
        type: array
        items: {$ref: "#/definitions/layer"}
        default: [{name: slab, mass: 398.0, stiffness: 1.0e+9, damping: 8.3e+4}]
        description: "support stack below the fasteners, top to bottom, each layer per rail and support; the last layer's spring rests on the ground or on the girder"
      margin: {$ref: "#/definitions/nonnegative", default: 20.0, description: "track beyond the wheels' extreme positions, m"}
      bridge:
        type: object
        additionalProperties: false
        description: "the support stack on the bridge where it differs from the subgrade's above (e.g. ballast lying on the deck, slab track on the subgrade), both models: only the keys that differ. Each key of bridge.fastener replaces that key of track.fastener (the others are inherited); bridge.layers, where given, replaces the whole list track.layers. Absent or null: the subgrade's stack on the bridge too. The supports on the bridge are those at 0 <= x <= n_spans * span_length, both ends included: a support over an abutment or a pier takes the bridge's stack, its bottom spring resting on the ground there. The rail, support_spacing and rail_elements_per_bay are the same along the line. bridge.mass_per_length less this stack's track mass is the girders' (ttbpdem show-config)"
        properties:
          fastener:
            type: object
            additionalProperties: false
            description: "the bridge's fastener keys that differ from track.fastener (same meaning and units)"
            properties:
              stiffness: {$ref: "#/definitions/positive", description: "N/m per rail and support"}
              damping: {$ref: "#/definitions/nonnegative", description: "N s/m per rail and support"}
              lateral_stiffness: {$ref: "#/definitions/positive", description: "spatial model, N/m per rail and support"}
              lateral_damping: {$ref: "#/definitions/nonnegative", description: "spatial model, N s/m per rail and support"}
              torsional_stiffness: {type: [number, "null"], exclusiveMinimum: 0, description: "spatial model, N m/rad; null: from the bridge's vertical stiffness as in track.fastener"}
              torsional_damping: {type: [number, "null"], minimum: 0, description: "spatial model, N m s/rad; null: from the bridge's vertical damping as in track.fastener"}
          layers:
            type: array
            items: {$ref: "#/definitions/layer"}
            description: "the bridge's support stack below the fasteners, top to bottom, each layer per rail and support (as track.layers); the last layer's spring rests on the girder (on the ground over a pier or abutment)"

  bridge:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_spans: {type: integer, minimum: 1, default: 3}
      span_length: {$ref: "#/definitions/positive", default: 32.0, description: "m"}
      E: {$ref: "#/definitions/positive", default: 3.45e+10, description: "girder Young's modulus, Pa"}
      I: {$ref: "#/definitions/positive", default: 10.95, description: "girder vertical second moment, m4"}
      mass_per_length: {$ref: "#/definitions/positive", default: 36287.0, description: "mass per metre of the whole deck: girder, track and secondary dead load, kg/m (the value of the measured or design first frequency with the track on). The girder beams carry it less the track mass the model carries on its own masses on the bridge (both rails and the bridge's track layers per metre, track.bridge.layers where given: 2 (rail.mass_per_length + sum of layers' mass / support_spacing)), so the deck mass is counted once; it must exceed that track mass. ttbpdem show-config prints the girder's own mass, the modelled track mass and the closed-form frequencies of both"}
      damping_ratio: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.05, description: "damping ratio of the coupled track-bridge model's lowest bridge modes of bending orders 1 and 2 (a span's first and second vertical bending), from the girders' Rayleigh damping fitted to those modes (the track's own dampers add their small share), below 1 (critical damping)"}
      elements_per_span: {type: integer, minimum: 2, default: 16}
      spatial:
        type: object
        additionalProperties: false
        default: {}
        description: "3D bridge of the spatial model (ttbpdem.bridge3d; Yu & Mao 2017 Sec. 2.4, Figs. 7 and 9): each span a chain of 3D beam elements (axial, torsion, vertical and lateral bending; bridge.E, span_length, elements_per_span, damping_ratio above) on two bearings per end, on piers standing on foundation springs. Mass: the concrete density * A(x) plus bridge.mass_per_length - density * mid_section.A (track and secondary dead load, less the track a coupled model carries itself) along the axis. Table 1 of the paper: 2.731 / 3.711 / 4.061 / 5.026 / 5.139 Hz; these defaults give 2.967 / 3.418 / 3.977 / 4.826 / 4.867 Hz with the same mode names (pier height, bearing and foundation stiffnesses are not in the paper: chosen for that, see each key)"
        properties:
          enabled: {type: boolean, default: false, description: "the spatial model's track rests on this 3D bridge (its bottom layers on the deck through rigid arms at the track's eccentricity, vertically and laterally); false: on the planar model's vertical girders, with the Rayleigh damping fitted to the coupled modes (ttbpdem.damping.coupled_rayleigh). The planar model always uses those girders"}
          mid_section: {$ref: "#/definitions/girder_section", default: {A: 8.89, Iy: 10.95, Iz: 85.90, GIt: 2.898e+11}, description: "girder mid section 2-2 of Fig. 9"}
          end_section: {$ref: "#/definitions/girder_section", default: {A: 12.95, Iy: 15.23, Iz: 99.45, GIt: 3.456e+11}, description: "girder end section 1-1 of Fig. 9, at each support"}
          taper_length: {$ref: "#/definitions/nonnegative", default: 16.0, description: "the section varies linearly from end_section at each support to mid_section at this distance from it, constant beyond (each element takes the section at its centre), m, at most span_length / 2; 16 (half of the 32 m span): linear over each half-span, the only reading of Fig. 9's two sections; 0: prismatic mid section"}
          density: {$ref: "#/definitions/positive", default: 2500.0, description: "girder concrete, kg/m3 (8.89 m2 * 2500 = 22.2 t/m, the girder's own mass in reference/paper-case.yaml)"}
          radius_of_gyration: {$ref: "#/definitions/nonnegative", default: 3.5, description: "of the deck mass beyond the concrete about the girder axis, for the roll inertia, m (3.5: spread evenly over a 12 m deck, 12 / sqrt(12); assumed, not in the paper)"}
          track_eccentricity: {type: number, minimum: -10.0, maximum: 10.0, default: 2.5, description: "e of Fig. 7 / Table 2: lateral offset of the track centre from the girder axis, m (+y), on the deck: within 10 m (a double-track high-speed box girder is 12-13.4 m wide, its tracks at +-2.5 m)"}
          rail_height: {type: number, default: 1.8, description: "h of Fig. 7 / Table 2: rail level above the girder centroid, m"}
          rayleigh_modes: {type: array, items: {type: integer, minimum: 1}, minItems: 2, maxItems: 2, default: [1, 5], description: "the two modes of the bridge alone (numbered from 1 by frequency) that the Rayleigh damping alpha M + beta K gives bridge.damping_ratio; [1, 5]: Table 1's first (pier/beam longitudinal) and fifth (first vertical) mode, the band between gets less"}
          bearing:
            type: object
            additionalProperties: false
            default: {}
            description: "two bearings at each girder end, at y = +-half_spacing, each a spring-damper per direction between the girder (rigid arm from its axis) and the pier top (rigid arm) or the ground"
            properties:
              depth: {$ref: "#/definitions/nonnegative", default: 0.0, description: "bearing level below the girder centroid, m. 0 (default): the springs act at the girder axis, as Fig. 7 draws them; the geometric value, about 1.9 m (a 3.05 m deep girder with h = 1.8 m), couples the vertical and lateral bending to the longitudinal and roll motion and lowers Table 1's modes 2-5 by 3-10 %"}
              half_spacing: {$ref: "#/definitions/positive", default: 2.2, description: "lateral distance of each bearing from the girder axis, m (under the webs of a box with a 5.5 m wide bottom slab; assumed, not in the paper)"}
              vertical_stiffness: {$ref: "#/definitions/positive", default: 1.0e+11, description: "kbbz of Fig. 7, per bearing, N/m (not in the paper: a pot bearing, practically rigid beside the girder's 48 EI / L^3 = 5.5e8 N/m)"}
              vertical_damping: {$ref: "#/definitions/nonnegative", default: 0.0, description: "cbbz, per bearing, N s/m (0: the bridge's damping is the Rayleigh damping)"}
              lateral_stiffness: {$ref: "#/definitions/positive", default: 4.3e+8, description: "kbby of Fig. 7, per bearing, N/m (not in the paper: chosen with pier.height so the lateral modes come near Table 1's)"}
              lateral_damping: {$ref: "#/definitions/nonnegative", default: 0.0, description: "cbby, per bearing, N s/m"}
              longitudinal_stiffness: {$ref: "#/definitions/positive", default: 1.0e+11, description: "per bearing, N/m (not in the paper: fixed, so the three girders tie the piers together and Table 1 has a single pier/beam longitudinal mode)"}
              longitudinal_damping: {$ref: "#/definitions/nonnegative", default: 0.0, description: "per bearing, N s/m"}
              sliding_end: {enum: [none, left, right], default: none, description: "the girder end (left: lower x) whose bearings slide freely along the bridge; none: both ends fixed longitudinally (Table 1 has one longitudinal mode, not one per fixed pier)"}
          pier:
            type: object
            additionalProperties: false
            default: {}
            description: "one pier under each support, 3D beam elements from the foundation springs up to the bearings' level; section of Fig. 9"
            properties:
              rigid: {type: boolean, default: false, description: "no piers: the bearings stand on the ground (the paper's single-beam model of Sec. 4.2)"}
              abutments: {type: boolean, default: false, description: "the two end supports are abutments (bearings on the ground), piers under the intermediate supports only; false: a pier under every support"}
              height: {$ref: "#/definitions/positive", default: 15.0, description: "foundation to bearings, m (not in the paper: 15 m gives Table 1's first mode, pier/beam longitudinal, at 2.97 Hz against 2.731 Hz)"}
              elements: {type: integer, minimum: 1, default: 4}
              E: {$ref: "#/definitions/positive", default: 3.15e+10, description: "Pa (Fig. 9)"}
              A: {$ref: "#/definitions/positive", default: 7.60, description: "m2 (Fig. 9)"}
              Iy: {$ref: "#/definitions/positive", default: 13.45, description: "second moment for the longitudinal sway (about the lateral axis), m4 (Fig. 9)"}
              Ix: {$ref: "#/definitions/positive", default: 35.17, description: "second moment for the lateral sway (about the longitudinal axis), m4 (Fig. 9)"}
              GIt: {$ref: "#/definitions/positive", default: 2.4553e+11, description: "torsional rigidity G It, N m2 (Fig. 9: 'It = 245.53 G.Pa.m4', read as GPa m4)"}
              density: {$ref: "#/definitions/positive", default: 2500.0, description: "kg/m3 (as the girder's)"}
              foundation:
                type: object
                additionalProperties: false
                default: {}
                description: "springs at each pier's base node (not in the paper, which names kbpy and kbpz only; the rocking and torsion springs keep the base from being a mechanism). Defaults: a stiff pile-group foundation, the pier's own bending doing most of the sway"
                properties:
                  horizontal_stiffness: {$ref: "#/definitions/positive", default: 5.0e+10, description: "kbpy, both horizontal directions, N/m"}
                  horizontal_damping: {$ref: "#/definitions/nonnegative", default: 0.0, description: "cbpy, N s/m"}
                  vertical_stiffness: {$ref: "#/definitions/positive", default: 5.0e+11, description: "kbpz, N/m"}
                  vertical_damping: {$ref: "#/definitions/nonnegative", default: 0.0, description: "cbpz, N s/m"}
                  lateral_rocking_stiffness: {$ref: "#/definitions/positive", default: 1.0e+13, description: "about the longitudinal axis, N m/rad"}
                  longitudinal_rocking_stiffness: {$ref: "#/definitions/positive", default: 1.0e+13, description: "about the lateral axis, N m/rad"}
                  torsional_stiffness: {$ref: "#/definitions/positive", default: 1.0e+13, description: "about the vertical axis, N m/rad"}

  simulation:
    type: object
    additionalProperties: false
    default: {}
    properties:
      model: {enum: [planar, spatial], default: planar, description: "vehicle-track-bridge model: planar (vertical, 10-DOF vehicles on one lumped rail) or spatial (the paper's 3D model: 38-DOF vehicles on two rails, trace-line contact with Hertz and Kalker creep); the responses each gives are in ttbpdem.models.<model>.RESPONSES"}
      dt:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-3
        default: 1.0e-3
        description: >
          Newmark time step, s; at most 1e-3 (ttbpdem.models.DT_MAX), the default. Peak
          errors against dt = 5e-5 on the default config's planar model, worst of 8 rough
          samples of its spectrum (smooth track in brackets), every step stored, for dt =
          1e-2 / 5e-3 / 2e-3 / 1e-3 / 5e-4 / 2.5e-4 / 1e-4 s: largest wheel/rail force
          104 / 12.7 / 14.2 / 3.9 / 1.9 / 1.05 / 0.48 % (3.1 / 4.1 / 2.0 / 0.15 / 0.09 / 0.49 /
          0.12 %); smallest force of each wheel, in % of its 78.5 kN static load, 75 / 10.6 /
          10.2 / 4.5 / 3.2 / 2.3 / 0.32; deck acceleration 537 / 52 / 15 / 7.3 / 4.7 / 1.3 /
          0.12 %; deck deflection 0.6 / 0.09 / 0.02 / 0.01 % and car-body acceleration 10.8 /
          0.55 / 0.08 / 0.04 %, converged below. So at the bound the wheel/rail force peaks
          are up to 3.9 % (mean 2.2 %) and the deck acceleration up to 7 % off, the deck
          deflection and car-body response within 0.05 %; for forces and deck acceleration
          within 1 % use 1e-4 (10 times the run time).
      output_every:
        type: integer
        minimum: 1
        default: 5
        description: >
          store every k-th step, at most the run's number of steps. The stored series is
          sampled at output_every * dt: at the default 5 ms its peaks of the wheel/rail
          force are 1.2 % (up to 4.4 %) and of the deck acceleration 4 % below the
          converged every-step peaks, whatever dt
      start_before_bridge: {$ref: "#/definitions/nonnegative", default: 100.0, description: "leading wheelset before the bridge at t = 0, m"}
      exit_margin: {$ref: "#/definitions/nonnegative", default: 0.0, description: "run on after the last wheelset left the bridge, m"}
      contact_tolerance: {$ref: "#/definitions/positive", default: 1.0e-8, description: "relative tolerance of the contact iteration"}
      max_iterations: {type: integer, minimum: 1, default: 50}
      gravity: {$ref: "#/definitions/nonnegative", default: 9.81, description: "m s-2"}
      contact: {enum: [hertz, rigid], default: hertz, description: "normal wheel/rail contact of the planar model: hertz (a Hertz spring per wheel, F = (dz/G)^1.5, no tension; build_model warns when omega dt of the contact, linearised at the static load on the wheelset mass, exceeds 2) or rigid (the wheels follow the rail, the force may become a pull: output steps with a force <= 0 are counted in wheel_lift). The spatial model takes hertz only"}
      lateral_ramp: {$ref: "#/definitions/nonnegative", default: 20.0, description: "spatial model: the lateral irregularities and the cross level fade in (half cosine) over this many metres ahead of the leading wheelset's start position, so the train starts in static equilibrium (m; 0: none). Keep it within start_before_bridge"}
      solver: {enum: [exact, fast], default: exact, description: "both models (ttbpdem.models.SOLVERS): exact solves every track-bridge row that can move in every step (the planar model all, the spatial model all but the track more than 45 m ahead of the train, held at rest); fast holds at rest the track more than window_behind behind the rear wheelset before the bridge and more than window_ahead ahead of the train, in both models; the planar model's structure then takes a step's first contact correction only (the later ones move the rail under the wheels by its compliance); the spatial model computes the point compliances by factored products and each wheelset's Newton to a looser inner tolerance. docs/performance.md gives its speed and its error against exact"}
      on_failure: {enum: [stop, record], default: stop, description: "what a batch of the simulate stage does with a sample whose simulation fails (the contact iteration does not converge, a wheel leaves the contact table, the state diverges): stop (the batch stops with an error naming every failed sample and why; nothing is written) or record (the batch is written with the failed samples named in its failure variable and their series NaN; pdem then stops naming them, as its points' probabilities need every point; mcm, compare and reliability use the samples that ran and carry the failed ones' count and names, the reliability an upper bound that counts each as beyond every limit). The sweeps stop either way"}
      window_behind: {$ref: "#/definitions/positive", default: 20.0, description: "both models with solver fast: track more than this far behind the rear wheelset (and before the bridge, less this distance) is held at rest, m (ttbpdem.models.rest_behind; the sweep in tests/test_fast_solver.py and docs/performance.md chose the default)"}
      window_ahead: {$ref: "#/definitions/positive", default: 20.0, description: "both models with solver fast: track more than this far ahead of the leading wheelset is held at rest, m, the bridge entering whole once the leading wheelset is this close to it (ttbpdem.models.active_rows; the exact solver holds the spatial model's track 45 m ahead, ttbpdem.models.REST_AHEAD, and none of the planar model's; the sweep in tests/test_fast_solver.py and docs/performance.md chose the default)"}

  contact:
    type: object
    additionalProperties: false
    default: {}
    description: "the wheel/rail contact: the spatial model reads every key (its contact table, stage contact_table); the planar model only hertz_formula (the Hertz constant of its wheels, of radius Rw0)"
    properties:
      wheel_profile: {enum: [lma, s1002], default: lma}
      rail_profile: {enum: [chn60, uic60], default: chn60}
      rail_cant: {type: [number, "null"], minimum: 0, maximum: 0.1, default: null, description: "rail inclination tan(beta), at most 0.1 (1:40 = 0.025, 1:20 = 0.05); null: the rail profile's nominal, chn60 and uic60 0.025 (src/ttbpdem/data/profiles/nominal_geometry.yaml, with sources)"}
      gauge: {type: [number, "null"], minimum: 1.0, maximum: 1.7, default: null, description: "track gauge, m, in [1.0, 1.7] and wider than back_to_back; the shift range (lateral_shift) must reach the flange contact it gives; null: the rail profile's nominal, chn60 and uic60 1.435 (nominal_geometry.yaml)"}
      back_to_back: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "wheelset back-to-back (flange-back) distance, m; null: the wheel profile's nominal, lma 1.353 (Chinese wheelsets), s1002 1.360 (the Manchester benchmark; nominal_geometry.yaml)"}
      nominal_rolling_radius: {type: number, minimum: 0.2, maximum: 0.7, default: 0.46, description: "the wheels' rolling radius at the tape circle, m: of every wheel of the spatial model (its contact table), so the vehicle types' Rw0 must equal it there"}
      gauge_depth: {type: [number, "null"], minimum: 0.005, maximum: 0.030, default: null, description: "depth below the rail top at which the gauge is measured, m; null: the rail profile's standard value, chn60 0.016 (Chinese convention, TB/T 2341 / GB 50090: 16 mm below the rail top), uic60 0.014 (EN 13848-1:2019, 4.2.2)"}
      profile_smoothing: {type: [number, "null"], minimum: 0, maximum: 1.0e-5, default: null, description: "spline representation of the wheel and rail profiles for the contact location (trace line, rolling radius, contact angle, equivalent conicity): RMS residual against the profile points, m, 0 = interpolating; null: each profile's default (ttbpdem.contact.profiles.PROFILE_SMOOTHING), 0 for lma, s1002, chn60 and uic60: their spline then keeps the equivalent conicity of the points (a 1e-6 m smoothing changed it by up to 11 % at 1-3 mm amplitude)"}
      curvature_smoothing: {type: [number, "null"], minimum: 0, maximum: 1.0e-5, default: null, description: "second spline representation of the same profile points for the contact curvatures (Hertz ellipse, Kalker coefficients), evaluated at the contact points of profile_smoothing's spline: RMS residual against the points, m, 0 = interpolating; null: each profile's default at the noise of its file (ttbpdem.contact.profiles.CURVATURE_SMOOTHING): lma 3e-8 (points written to 0.1 um, whose interpolated tread curvature wanders +-2 1/m and a*b*C11 by 5 % rms), chn60 3e-8 (a faded kink at the crown centre), s1002 and uic60 0 (smooth on interpolation)"}
      lateral_shift:
        type: object
        additionalProperties: false
        default: {}
        properties:
          min: {type: number, minimum: -0.03, exclusiveMaximum: 0, default: -0.012, description: "m, below 0; with max, reaching each wheel's flange contact (LMA/CHN60 at nominal geometry: 9.75 mm) and the largest conicity amplitude"}
          max: {type: number, exclusiveMinimum: 0, maximum: 0.03, default: 0.012, description: "m, above 0; see min"}
          step: {$ref: "#/definitions/positive", default: 5.0e-5, description: "m, dividing max - min into equal steps, at most a quarter of the smallest conicity amplitude"}
      yaw: {type: array, items: {type: number, minimum: -0.05, maximum: 0.05}, minItems: 1, default: [0.0], description: "wheelset yaw angles, rad"}
      hertz_formula: {enum: [paper_lm, conical, worn], default: paper_lm, description: "Hertz constant G of Eq. (2)"}
      young_modulus: {$ref: "#/definitions/positive", default: 2.06e+11}
      poisson_ratio: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, default: 0.3}
      kalker_poisson: {enum: [0.25], default: 0.25, description: "column of Kalker's table"}
      saturation:
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: false, description: "Shen-Hedrick-Elkins creep saturation"}
          friction: {$ref: "#/definitions/positive", default: 0.3}
      two_point_gap:
        type: number
        minimum: 0
        maximum: 1.0e-3
        default: 1.0e-4
        description: "a second gap minimum (>= 2 mm away on the wheel) within this gap flags two-point contact, m"
      conicity_amplitudes:
        type: array
        items: {$ref: "#/definitions/positive"}
        minItems: 1
        default: [0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.007, 0.008, 0.009, 0.010]
        description: "wheelset amplitudes for the equivalent conicity, m"

  deterministic:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_modes: {type: integer, minimum: 1, default: 6, description: "natural frequencies and modes of the track-bridge model written to deterministic.nc (and the default of ttbpdem modes), lowest first"}

  speed_sweep:
    type: object
    additionalProperties: false
    default: {}
    properties:
      speeds_kmh:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/definitions/speed"}
        default: [100, 125, 150, 175, 200, 225, 250, 275, 300, 325, 350, 375, 400, 425, 450, 475, 500, 525, 550, 575, 600]
        description: "speeds of the smooth-track sweep (and of the random one, random_sweep), km/h"

  random_sweep:
    type: object
    additionalProperties: false
    default: {}
    description: "the dynamic coefficient of the mid-span deflection on the random track against speed (Yu & Mao 2017, Fig. 19, ttbpdem.sweep): at every speed of speed_sweep.speeds_kmh the PDEM points run on their irregularities (one job a speed); the density of each span's coefficient follows by the equivalent extreme-value event (pdem.extreme_cells, grid_margin, limiter, cfl); made only where enabled (target random_sweep)"
    properties:
      enabled: {type: boolean, default: false, description: "make random_sweep.nc and figures/random_sweep.png in the default target"}
      quantile: {type: number, exclusiveMinimum: 0.5, exclusiveMaximum: 1, default: 0.99, description: "upper quantile of the coefficient drawn beside its mean"}

  efficiency:
    type: object
    additionalProperties: false
    default: {}
    description: "how many samples PDEM and MCM need for the same accuracy (ttbpdem.efficiency): PDEM at each point count and MCM subsets, both against the run's own MCM samples (points.mcm.n_samples, the reference); made only where enabled"
    properties:
      enabled: {type: boolean, default: false, description: "make efficiency.nc, efficiency.csv and figures/efficiency.png in the default target"}
      n_points:
        type: array
        minItems: 1
        items: {type: integer, minimum: 2}
        default: [101, 211, 401, 809]
        description: "PDEM point counts (primes: every Korobov vector a candidate), each its own job"
      mcm_counts:
        type: array
        minItems: 2
        items: {type: integer, minimum: 2}
        default: [50, 100, 200, 400, 800]
        description: "MCM subset sizes, each below points.mcm.n_samples"
      n_boot: {type: integer, minimum: 10, default: 100, description: "subsets drawn at each size"}
      seed: {type: integer, minimum: 0, default: 0, description: "seed of the subsets"}

  summary:
    type: object
    additionalProperties: false
    default: {}
    description: "the paper's Section 4 numbers beside the run's (results/<study>/summary.csv, ttbpdem.summary); made only where enabled"
    properties:
      enabled: {type: boolean, default: false, description: "make summary.csv (rule summary) in the default target"}
      vehicle_displacement: {type: string, default: carbody2_displacement, description: "response of the PDEM-MCM deviation, the wall times and the std ratio (the paper's car body 3, Fig. 12); its variable carbody_vertical_displacement"}
      bridge_deflection: {type: string, default: span1_deflection, description: "response of the deflection spread (Fig. 16); its variable bridge_midspan_deflection"}
      vertical_acceleration: {type: string, default: carbody2_acceleration, description: "response of the car body's vertical acceleration range (the paper's car body 4, Fig. 17)"}
      lateral_acceleration: {type: [string, "null"], default: carbody2_lateral_acceleration, description: "response of the car body's lateral acceleration range (Fig. 18); null where the model has none (planar)"}
      probability: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.9973, description: "central probability of a spread (the paper's mean +- 3 std)"}
      paper_bridge_entry: {$ref: "#/definitions/nonnegative", default: 1.0, description: "s, the paper's figure time of the train's arrival on the bridge (its Fig. 12: on the bridge from 1.0 s to 2.0 s): its times are ours shifted by start_before_bridge / v less this"}
      against:
        description: "the same study run on the other spectrum of the paper's Sec. 4.4 (Figs. 16-18): its irregularity.spectrum and results folder; null: that spectrum's rows say not run"
        default: null
        oneOf:
          - type: "null"
          - type: object
            additionalProperties: false
            required: [spectrum, results]
            properties:
              spectrum: {enum: [german_low_interference, chinese_high_speed]}
              results: {type: string, minLength: 1, description: "its study.results folder"}

  responses:
    type: object
    minProperties: 1
    description: "responses analysed by pdem, mcm and compare; each key names one (and its files); a null value removes an inherited response"
    propertyNames: {pattern: "^[A-Za-z0-9_.-]+$"}
    default:
      carbody3_displacement: {variable: carbody_vertical_displacement, vehicle: 3}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [variable]
      properties:
        variable:
          enum: [bridge_midspan_acceleration, bridge_midspan_deflection,
                 carbody_lateral_acceleration, carbody_vertical_acceleration,
                 carbody_vertical_displacement, contact_position_on_rail,
                 derailment_coefficient, wheel_rail_lateral_force, wheel_rail_normal_force,
                 wheel_unloading_ratio, wheelset_lateral_displacement]
          description: "a response variable of the model (ttbpdem.models.<model>.RESPONSES); the spatial model's lateral ones need simulation.model: spatial"
        span: {type: integer, minimum: 1}
        vehicle: {type: integer, minimum: 1}
        wheelset: {type: integer, minimum: 1, maximum: 4}
        side: {enum: [left, right]}
        peak: {enum: [abs, max, min], default: abs, description: "extreme value: max |u|, max u or min u"}
        limits:
          type: object
          default: {}
          description: "named code limits of the run's extreme, in the response's unit, each a failure probability in the reliability stage (reliability.nc: PDEM's extreme-value density beyond the limit beside the MCM fraction with its 95 % Clopper-Pearson interval); a number is the shorthand for {value: NUMBER} (kind: the response's peak); a null value removes an inherited limit"
          additionalProperties:
            oneOf:
              - {type: number}
              - type: object
                additionalProperties: false
                required: [value]
                properties:
                  value: {type: number, description: "the limit b, in the response's unit"}
                  kind: {enum: [abs, max, min], description: "the extreme it bounds, failure beyond it: abs max|x| > b, max max x > b (one-sided limits: Q/P, wheel unloading), min min x < b; default the response's peak"}
                  description: {type: string, description: "where it comes from: code and clause"}

  pdem:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_cells: {type: integer, minimum: 3, default: 300, description: "cells of the response grid"}
      grid_margin: {$ref: "#/definitions/nonnegative", default: 0.1, description: "fraction of the sample range added on each side"}
      limiter: {enum: [van_leer, minmod, superbee], default: superbee, description: "TVD flux limiter (superbee diffuses least: on 300 cells its std of the deck acceleration is 2.8 % from the points' own, van Leer's 8.5 %)"}
      cfl: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.9, description: "largest Courant number of a sub-step"}
      extreme_cells: {type: integer, minimum: 3, default: 200, description: "cells of the extreme-value grid"}
      frame: {enum: [comoving, fixed], default: comoving, description: "solve for the deviation from the weighted mean of the points (comoving) or on the response grid (fixed, as the paper)"}

  mcm:
    type: object
    additionalProperties: false
    default: {}
    properties:
      kde_bandwidth:
        oneOf:
          - {enum: [scott, silverman]}
          - {$ref: "#/definitions/positive"}
        default: scott
        description: "KDE bandwidth rule or a bandwidth in the response's unit"

  dask:
    type: object
    additionalProperties: false
    default: {}
    properties:
      batch_size: {type: integer, minimum: 1, default: 100, description: "samples per Snakemake job"}
      scheduler_address: {type: [string, "null"], default: null, description: "existing Dask scheduler; null: a LocalCluster"}
      dashboard: {type: boolean, default: false, description: "open the LocalCluster's dashboard on 127.0.0.1:8787 (or a free port); false: no HTTP pages served"}
