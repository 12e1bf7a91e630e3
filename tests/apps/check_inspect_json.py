#!/usr/bin/python3
"""Checks `ncsmac inspect --json` output independently with numpy.

For every loop class: P solves the DARE (paper eq. riccati) to a relative residual of 1e-9,
L = (R + BᵀPB)⁻¹BᵀPA (eq. riccatisolution), the reported spectral radii are those of A and
A − BL, MSE/nMSE equal the direct sums of eq. MSEage / eq. normalizedMSE, the control-cost
weight is M = Lᵀ(BᵀPB + R)L, the full-information cost tr(PΣ), and the control cost the direct
sum tr(M Σ(Δ)) = Σ_{d=1..Δ} tr(M A^{d−1} Σ (A^{d−1})ᵀ) (docs/control.md).
Usage: ncsmac inspect FILE --json | check_inspect_json.py EXPECTED_CLASS_COUNT
"""
import json
import sys

import numpy as np


def main() -> int:
    document = json.load(sys.stdin)
    classes = document["loop_classes"]
    expected = int(sys.argv[1])
    assert len(classes) == expected, f"{len(classes)} classes, expected {expected}"
    for c in classes:
        A, B, S, Q, R, P, L = (np.array(c[k], dtype=float) for k in ("A", "B", "sigma", "Q", "R", "P", "L"))
        gain = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
        rhs = Q + A.T @ (P - P @ B @ np.linalg.solve(R + B.T @ P @ B, B.T @ P)) @ A
        residual = np.linalg.norm(P - rhs) / max(1.0, np.linalg.norm(P))
        assert residual < 1e-9, f"{c['name']}: DARE residual {residual}"
        assert np.allclose(L, gain, rtol=1e-9, atol=1e-12), f"{c['name']}: L"
        rho_open = max(abs(np.linalg.eigvals(A)))
        rho_closed = max(abs(np.linalg.eigvals(A - B @ L)))
        assert abs(c["open_loop_spectral_radius"] - rho_open) < 1e-9, c["name"]
        assert abs(c["closed_loop_spectral_radius"] - rho_closed) < 1e-9, c["name"]
        assert rho_closed < 1.0, c["name"]
        assert c["riccati_method"] in ("doubling", "schur"), c["name"]
        M = np.array(c["control_cost_weight"], dtype=float)
        M_direct = L.T @ (B.T @ P @ B + R) @ L
        assert np.allclose(M, M_direct, rtol=1e-9, atol=1e-12 * max(1.0, abs(M_direct).max())), \
            f"{c['name']}: M"
        assert abs(c["full_information_cost"] - np.trace(P @ S)) <= 1e-11 * np.trace(P @ S), c["name"]
        for age, cost in enumerate(c["control_cost"], start=1):
            direct = sum(np.trace(M @ np.linalg.matrix_power(A, d - 1) @ S @ np.linalg.matrix_power(A, d - 1).T)
                         for d in range(1, age + 1))
            assert abs(cost - direct) <= 1e-10 * direct, f"{c['name']}: control cost({age})"
        for age, (mse, nmse) in enumerate(zip(c["mse"], c["nmse"]), start=1):
            direct = sum(np.trace(np.linalg.matrix_power(A.T, d - 1) @ np.linalg.matrix_power(A, d - 1) @ S)
                         for d in range(1, age + 1))
            assert abs(mse - direct) <= 1e-11 * direct, f"{c['name']}: MSE({age})"
            assert abs(nmse - direct / np.trace(S)) <= 1e-11 * direct / np.trace(S), f"{c['name']}: nMSE({age})"
        print(f"{c['name']}: ok (residual {residual:.1e}, rho(A-BL) {rho_closed:.4f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
