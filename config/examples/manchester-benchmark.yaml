# The Manchester benchmark vehicle (Iwnicki S. (1998), Manchester benchmarks for rail
# vehicle simulation, Vehicle Syst. Dyn. 30(3-4), 295-313: vehicle 1, the passenger coach)
# alone at 120 km/h over the 50.1 m girder and ballasted track of
# config/examples/ave-s103-50m-girder.yaml, as TTB-2D runs it by default (its
# TrainProp_Manchester_BenchMark file).
# Over the AVE case (for its track and bridge) and the planar default (its extends:):
#   ttbpdem validate config/examples/manchester-benchmark.yaml
#
# What it should give (tests/test_examples.py checks both within 1 %):
#   * static axle load (32000 + 2 x 2615 + 4 x 1813) kg / 4 x g = 109.09 kN;
#   * largest static mid-span deflection 0.5152 mm (hand calculation: the girder's
#     influence line under the four axles, 2.56 m wheelbases 19 m apart);
#   * first frequency of the track and girder 3.16 Hz, as the AVE case.
extends: ave-s103-50m-girder.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: manchester-benchmark
  results: results/manchester-benchmark

train:
  speed_kmh: 120.0
  composition: [manchester]
  vehicle_types:
    end_front: null
    end_rear: null
    middle: null
    middle_light: null
    # Iwnicki (1998), per side as the schema asks: body 32 t, pitch 1.97e6 kg m2; bogie
    # frame 2615 kg, pitch 1476 kg m2; wheelset 1813 kg; primary vertical 1.2 MN/m and
    # 4 kN s/m, secondary vertical 0.43 MN/m and 20 kN s/m per side; bogie centres 19 m
    # apart, wheelbase 2.56 m; wheel radius 0.46 m. The benchmark has no coupler length:
    # 3 m from a bogie centre to each end (L = 25 m), as TTB-2D.
    manchester:
      {Mc: 32000.0, Jcy: 1.97e+6, Mt: 2615.0, Jty: 1476.0, mw: 1813.0,
       k1z: 1.2e+6, c1z: 4.0e+3, k2z: 4.3e+5, c2z: 2.0e+4,
       L: 25.0, Lc: 9.5, Lt: 1.28, Rw0: 0.46}

responses:
  carbody3_displacement: null     # one vehicle: the default's responses of cars 3 and 4 go
  carbody4_acceleration: null
  carbody1_acceleration: {variable: carbody_vertical_acceleration, vehicle: 1}
