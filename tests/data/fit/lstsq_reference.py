"""Reference least-squares fits for tests/suite/fit_optimum.rs, by numpy's lstsq.

Run: python3 tests/data/fit/lstsq_reference.py   (numpy 2.4.6 made the stored values)

The data are deterministic (no random generator), so tests/suite/fit_optimum.rs rebuilds them
exactly: `two_parameter_data` and `one_parameter_data` there follow these loops.
"""
import math

import numpy as np


def two_parameter_data():
    at, values = [], []
    i = 0
    for x in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0]:
        for y in [10.0, 30.0, 50.0, 70.0, 90.0]:
            if x > y + 20.0:
                continue  # a skipped corner, as Figure 6's R_c > R_u
            for k in range(3):
                v = (0.02 - 1e-6 * (x - 30.0) ** 2 - 2e-6 * (y - 60.0) ** 2
                     + 5e-7 * x * y + 0.003 * math.sin(1.7 * i + 0.3 * k))
                at.append((x, y))
                values.append(v)
                i += 1
    return at, values


def one_parameter_data():
    xs, values = [], []
    i = 0
    for j in range(11):
        x = j / 10.0
        for _ in range(4):
            xs.append(x)
            values.append(0.5 + 0.8 * x - 0.9 * x * x + 0.05 * math.cos(2.3 * i))
            i += 1
    return xs, values


def report(name, design, values):
    y = np.array(values)
    coef, _, rank, _ = np.linalg.lstsq(design, y, rcond=None)
    sse = float(np.sum((y - design @ coef) ** 2))
    sst = float(np.sum((y - y.mean()) ** 2))
    print(f"{name}: rank {rank}, n {len(values)}")
    print("  coefficients", [float(c) for c in coef])
    print("  r_squared", 1.0 - sse / sst)
    print("  residual_sd", math.sqrt(sse / (len(values) - design.shape[1])))


at, v = two_parameter_data()
report("two", np.array([[1, x, y, x * x, x * y, y * y] for x, y in at], dtype=float), v)
xs, v = one_parameter_data()
report("one", np.array([[1, x, x * x] for x in xs], dtype=float), v)
