# The numbers Yu Z., Mao J. (2017), "Probability analysis of train-track-bridge interactions
# using a random wheel/rail contact model", Eng. Struct. 144, 120-138, reports in its
# Section 4 and Table 1, read from its text (the figure captions and Sections 4.2-4.5):
# what ttbpdem.summary sets beside ours. Times are the paper's figure times, s; lengths m,
# accelerations m s-2, speeds km h-1, frequencies Hz.
pdem_mcm_max_deviation_pct: 1.84    # Sec. 4.2.2: "the maximum deviation in the vehicle response ... less than 1.84%"
n_points: 400                       # Sec. 4.2.2
n_samples: 9999
pdem_hours: 31                      # Sec. 4.2.2: same computer, MATLAB
mcm_hours: 680
std_min_over_max: 0.75              # Fig. 12d, car body 3 vertical displacement; "close to the modulation rate of 0.7"
deflection_time: 1.18               # Fig. 16, first mid-span deflection, PDF contour limits at 1.18 s
deflection_spread_mm: {german_low: 0.133, chinese: 0.051}   # 0.974-1.107 mm and 1.020-1.071 mm
deflection_spread_ratio: 2.60
vertical_acceleration_window: [2.20, 2.30]    # Fig. 17, car body 4, range of the PDF contours
vertical_acceleration_range: {german_low: 0.852, chinese: 0.311}
vertical_acceleration_ratio: 2.74
lateral_acceleration_window: [2.30, 2.40]     # Fig. 18, car body 4 (0.315 to -0.332 and 0.092 to -0.091 m s-2)
lateral_acceleration_range: {german_low: 0.647, chinese: 0.183}
lateral_acceleration_ratio: 3.54
resonance_speeds_kmh: [140, 420]              # Fig. 19, the calculated curve for f1 = 4.67 Hz (Ref. [46]); f_b = v / L, L = 24.775 m
girder_frequency: 4.95                        # Fig. 19, "calculated by PDEM (f0 = 4.95 Hz)"
table1_frequencies: [2.731, 3.711, 4.061, 5.026, 5.139]
table1_modes: [pier/beam longitudinal bending, beam lateral symmetric, beam lateral asymmetric,
               beam lateral symmetric, beam longitudinal bending]
