# The published 2D case: an 8-coach AVE S103 (ICE3 / Velaro E) at 300 km/h over a 50.1 m
# simply supported girder (EI = 1.7955e12 N m2, 69 t/m) on Zhai's ballasted track, the
# case of TTB-2D (Cantero D. (2022), TTB-2D: Train-Track-Bridge interaction simulation tool
# for Matlab, SoftwareX 20, 101253; its repository DanielCanteroNTNU/TTB-2D holds the data
# files this example takes its numbers from).
# Over the planar default (its extends: line):
#   ttbpdem validate config/examples/ave-s103-50m-girder.yaml
#   snakemake --cores 2 --configfile config/examples/ave-s103-50m-girder.yaml --until deterministic
#
# What it should give (tests/test_examples.py checks both within 1 %):
#   * largest static mid-span deflection under the train 1.198 mm (hand calculation with
#     the girder's influence line and the axle loads below: 1.1985 mm; with symmetric
#     end cars it would be 1.186 mm: the end cars' long noses matter);
#   * first frequency of the track and girder 3.16 Hz (closed form with the modelled
#     track's 1425 kg/m on the girder's 69 t/m: 3.160 Hz; the girder alone 3.192 Hz).
# Static axle loads 152.1 kN (end and coaches 2, 3, 6, 7), 135.9 kN (coaches 4, 5).
extends: ../planar.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: ave-s103-50m-girder
  results: results/ave-s103-50m-girder

train:
  speed_kmh: 300.0
  # coach 1 leads with its nose, coach 8 is the same car turned round
  composition: [end_front, middle, middle, middle_light, middle_light, middle, middle, end_rear]
  vehicle_types:
    tractor: null                       # the default's types are not used
    trailer: null
    # Goicolea J.M. (2014), Simplified mechanical description of AVE S-103 - ICE3 Velaro E
    # high speed train, UPM, https://oa.upm.es/43946/ (as in TTB-2D's TrainProp_AVE_S103_*
    # files): body, bogie and wheelset masses, pitch inertias, suspension per side;
    # bogie centres 17.375 m apart, axle base 2.5 m, 3.7 m from a bogie centre to a
    # coupler, 4.76 m to the nose tip of an end car (end cars 25.835 m, middle cars
    # 24.775 m over couplers, as DB's class 403 data). Rw0: 920 mm new wheels.
    end_front: &end_car
      {Mc: 47800.0, Jcy: 1957888.0, Mt: 3500.0, Jty: 1715.0, mw: 1800.0,
       k1z: 1.2e+6, c1z: 1.0e+4, k2z: 3.5e+5, c2z: 2.0e+4,
       L: 25.835, Lc: 8.6875, Lt: 1.25, front_overhang: 4.76, Rw0: 0.46}
    end_rear:
      <<: *end_car
      front_overhang: null
      rear_overhang: 4.76
    middle:
      <<: *end_car
      L: 24.775
      front_overhang: null
    middle_light:                       # coaches 4 and 5
      <<: *end_car
      Mc: 41200.0
      Jcy: 1687552.0
      Jty: 1372.0
      L: 24.775
      front_overhang: null

# Zhai W.M., Wang K.Y., Lin J.H. (2004), Modelling and experiment of railway ballast
# vibrations, J. Sound Vib. 270, 673-683, as TTB-2D's TrackProp_Zhai_et_al files give it
# for its one lumped track per sleeper (pad 6.5e7 N/m and 7.5e4 N s/m, sleeper 2 x 125.5 kg,
# ballast 531.4 kg on 1.3775e8 N/m and 5.88e4 N s/m, sub-ballast 7.75e7 N/m and 3.115e4
# N s/m), halved here per rail. (Zhai's pad stiffness is often quoted per rail seat; TTB-2D
# takes it per sleeper, and so does this example, to compare with it.) TTB-2D lays the
# ballast mass on the girder and the sleepers on the ballast spring there; here the one
# stack runs over the bridge as well, the ballast mass on the sub-ballast spring: its
# modes (~100 Hz) leave the first frequency as it is.
track:
  rail: {E: 2.059e+11, I: 3.217e-5, mass_per_length: 60.64}
  support_spacing: 0.6
  fastener: {stiffness: 3.25e+7, damping: 3.75e+4}
  layers:
    - {name: sleeper, mass: 125.5, stiffness: 6.8875e+7, damping: 2.94e+4}
    - {name: ballast, mass: 265.7, stiffness: 3.875e+7, damping: 1.5575e+4}

# TTB-2D's bridge: He X., Zhang N., De Roeck G. (2003), Dynamic analysis of high speed
# railway bridge under articulated trains, Comput. Struct. 81, 2467-2478: E = 35 GPa,
# I = 51.3 m4, 69 t/m, 1 % damping (TTB-2D's span 50 m; this case 50.1 m).
bridge:
  n_spans: 1
  span_length: 50.1
  E: 3.5e+10
  I: 51.3
  mass_per_length: 70425.28     # the whole deck: the girder's 69000 kg/m and the modelled
                                # track's 2 (60.64 + (125.5 + 265.7) / 0.6) = 1425.28 kg/m
  damping_ratio: 0.01
  elements_per_span: 16

simulation:
  start_before_bridge: 30.0

speed_sweep:
  speeds_kmh: [200, 250, 300, 350]

responses:
  carbody3_displacement: null
  carbody4_acceleration: null
  wheel1_left_force: null
  span1_deflection: {variable: bridge_midspan_deflection, span: 1}
  span1_acceleration:
    variable: bridge_midspan_acceleration
    span: 1
    limits:                                          # ballasted track: not the base file's 5.0
      en1990_ballastless: null
      en1990_ballasted: {value: 3.5, kind: abs, description: "EN 1990:2002/A1:2005 Annex A2, A2.4.4.2.1(4): peak deck acceleration, ballasted track, 3.5 m s-2"}
  carbody1_acceleration: {variable: carbody_vertical_acceleration, vehicle: 1}
