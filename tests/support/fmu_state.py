"""Bit-identical comparison of two runs (tests/test_fmu_state.py, test_fmu_state_model_exchange.py)."""

import numpy as np


def assert_bit_identical(a, b):
    assert a.shape == b.shape, (a.shape, b.shape)
    assert a.dtype == b.dtype == np.float64
    assert np.array_equal(a, b), f"first difference at row {np.argwhere(a != b)[0]}"
    assert a.tobytes() == b.tobytes()  # also distinguishes -0.0 from 0.0
