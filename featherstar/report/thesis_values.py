"""Published numbers of the thesis, used only to print them next to ours in reports.

Nothing in the model reads these; they are the comparison column of ``report.md`` and
``docs/reproduction.md``. Units as printed in the thesis.
"""

#: Tab 5.1, kinematic mean model.
TAB_5_1 = {"arm_length_m": 0.140, "n_brachials": 79, "n_pinnulars": 20, "pinnule_length_m": 0.012,
           "calyx_diameter_mm": 7.0, "n_cirri": 30, "n_cirrals": 29, "volume_cm3": 5.15,
           "mass_g": 5.57, "weight_in_water_g": 0.29}

#: Tab 5.4 (g).
TAB_5_4 = {"wet_mass_g": 5.57, "mass_in_water_g": 0.29, "payload_avg_kin_g": 1.40,
           "payload_mrv_g": 0.73, "payload_avg_dyn_g": 1.36}

#: Tab 5.5: pinnule angle [deg] (None = without) -> (mass g, thrust mN, v mm/s or None).
TAB_5_5 = {None: (0.03, 0.25, None), 20: (0.94, 9.26, 27.34), 45: (1.13, 11.03, 31.25),
           67: (1.40, 13.73, 36.33), 90: (1.59, 15.62, 39.45)}

#: Tab 5.6: (T degC, p MPa, x) -> (rho kg m-3, mu Pa s, nu m2 s-1).
TAB_5_6 = {(-1.84, 2.70, 0.0344): (1026.66, 1.860e-3, 1.812e-6),
           (10.0, 0.1, 0.0344): (1024.70, 1.321e-3, 1.289e-6)}

#: Tab 5.7 columns: frequency Hz, v mm/s, u mm/s, E cal/h, COT cal/g/km.
TAB_5_7 = {
    "frequency_hz": [0.21, 0.24, 0.28, 0.31, 0.34, 0.38, 0.42, 0.45, 0.48, 0.52],
    "v_mm_s": [3.7, 7.6, 11.5, 15.2, 18.9, 22.5, 26.0, 29.4, 32.9, 36.3],
    "u_mm_s": [12.3, 18.5, 23.2, 27.3, 31.3, 34.8, 38.1, 41.4, 44.6, 47.8],
    "energy_cal_h": [5.2, 6.9, 8.9, 11.2, 13.9, 17.0, 20.5, 24.4, 28.7, 33.6],
    "cot_cal_g_km": [70.3, 45.1, 38.3, 36.7, 36.8, 37.7, 39.4, 41.3, 43.5, 46.2],
}

#: MRV (Sec 5.6).
MRV = {"v_mrv_mm_s": 17.59, "u_mrv_mm_s": 28.96, "energy_mrv_cal_h": 12.35,
       "cot_vertical_cal_g_km": 35.0, "cot_horizontal_cal_g_km": 21.3}

#: Force split of Sec 5.3 at the observed speed (mN) and speeds (mm/s).
SEC_5_3 = {"thrust_mN": 13.72, "arm_drag_mN": 10.05, "weight_mN": 2.83, "body_drag_mN": 0.84,
           "vertical_speed_mm_s": 36.28, "horizontal_speed_mm_s": 47.75, "payload_g": 1.40,
           "energy_cal_h": 33.6, "cot_cal_g_km": 46.2}

#: Reynolds statistics of Sec 5.3 / Fig 5.10.
REYNOLDS = {"mean": 8.6, "max": 138.0, "share_below_1": 0.23, "share_below_20": 0.90}

#: Inverse dynamics of Sec 5.4: peak joint loads.
SEC_5_4 = {"max_lateral_force_mN": 1.54, "max_backward_force_mN": -2.56,
           "max_moment_mNm": 0.12, "recovery_moment_mNm": 0.03}

#: Tab 6.1: P. kerguelensis vs a fish of 5.57 g (Sec 6.3). (crinoid, fish); None = not given.
TAB_6_1 = {"u_mrv_mm_s": (29.0, 195.0), "cot_cal_g_km": (21.3, 1.9), "cot_cal_g_h": (2.2, 1.3),
           "cot_effective_cal_g_h": (2.0, None), "drag_mN": (6.5, 2.0),
           "drag_at_fish_speed_mN": (293.9, 2.0)}
#: Sec 6.3: Brett & Glass (1973) COT of a 5.57 g sockeye salmon [cal g-1 km-1].
BRETT_GLASS_COT = 0.9
