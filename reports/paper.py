"""The papers' published numbers that bguard's tables stand beside.

BG = Mandad & Campen, "Bézier Guarding", ACM TOG 2020 (Sec. 5);
RBG = Khanteimouri, Mandad & Campen, "Rational Bézier Guarding", SGP 2022 (Sec. 5).
"""

# BG Table 1 (Sec. 5.2): 1000 instances per dataset.
TABLE1 = {
    "exact": {"A": (0, 1000), "B": (0, 1000), "C": (0, 1000), "D": (0, 1000)},  # (failure, success)
    "float": {"A": (0, 1000), "B": (2, 998), "C": (0, 1000), "D": (13, 987)},
}

# BG Table 2 (Sec. 5.3): the regular subset of the clipart dataset of Hu et al. 2019.
TABLE2 = {
    "float": {"Step (1) failure": 0, "Step (2) failure": 38, "Step (3) failure": 32, "Step (4) failure": 23,
              "Success": 10613, "Total": 10706},
    "exact": {"Step (1) failure": 0, "Step (2) failure": 0, "Step (3) failure": 0, "Step (4) failure": 0,
              "Success": 10706, "Total": 10706},
}

# BG Table 3 (Sec. 5.5): mean ms per step, clipart inputs of ~10/~100/~1000 curves (+-10%).
TABLE3_ROWS = ["Step (1)", "Step (2)", "Step (3)", "Step (4)+(5)", "Total"]
TABLE3 = {
    "float": {10: [0.4, 21.1, 1.1, 0.4, 23.0], 100: [7.4, 419.2, 10.7, 3.4, 440.7],
              1000: [82.6, 5903.7, 89.5, 30.8, 6106.6]},
    "exact": {10: [2.3, 20.8, 11.3, 19.6, 54.0], 100: [26.0, 411.3, 166.0, 285.5, 888.8],
              1000: [228.8, 6010.6, 1246.7, 2418.4, 9904.5]},
}
TABLE3_BUCKETS = (10, 100, 1000)
TABLE3_TOLERANCE = 0.10

# BG Sec. 5.6 (mu table): 1000 clipart inputs; total elements and % degenerate in double.
MU_TABLE = {"1e-1": (1897e3, 0.0), "1e-2": (1416e3, 0.0), "1e-3": (1355e3, 0.0),
            "1e-4": (1353e3, 0.04), "1e-5": (1352e3, 0.14), "1e-6": (1352e3, 0.17)}

# BG Fig. 21: all scaled-Jacobian values of the ABCD meshes are > 1e-9.
FIG21_MIN = 1e-9

# RBG Sec. 5: average seconds on the rational-weighted ABCD sets (commodity laptop).
RBG_TIMING = {"Steps 1+2 (rational elements)": {"A": 3.2, "B": 3.8, "C": 1.3, "D": 0.35},
              "Steps 3+4 (linear elements)": {"A": 0.3, "B": 0.4, "C": 0.1, "D": 0.03}}
