#!/usr/bin/env python3
"""The figures doc/paper.md derives from the paper's own numbers, computed from those numbers.

The inputs are the paper's (doc/paper.md, "Figures": the mass, the CoM offset, Table 1, the maneuver,
the wheel's speed) and the motor's datasheet KV; each output line is "key: value", read by
test/doc_figures.txt so that the page's derived figures cannot drift from their inputs.
Usage: tools/paper_checks.py
"""
import math
import sys

MASS_KG = 22.61
G_MPS2 = 9.80665
COM_UM = (28.0, 22.0, 17.0)  # (0.028, 0.022, 0.017) mm
ROLL_DEG, PITCH_DEG = 30.0, 30.0
KV_RPM_PER_V, BUS_V = 420.0, 22.0
# Table 1, the bias KF's absolute error [nT] at t = 10 ... 60 s
TABLE1_X = (-5.4249, -1.4951, -0.4452, -0.1334, -0.0400, -0.0120)
TABLE1_Y = (-8.1374, -2.2428, -0.6679, -0.2002, -0.0601, -0.0180)
TABLE1_Z = (1.0850, 0.2990, 0.0890, 0.0267, 0.0080, 0.0024)


def main():
    if len(sys.argv) > 1:
        print(__doc__.strip())
        return 0 if sys.argv[1] in ("-h", "--help") else 2
    weight_n = MASS_KG * G_MPS2
    offset_um = math.sqrt(sum(c * c for c in COM_UM))
    print(f"weight_N: {weight_n:.1f}")
    print(f"com_offset_um: {offset_um:.1f}")
    print(f"gravity_torque_mNm: {weight_n * offset_um * 1e-3:.2f}")
    # the body's z axis from the vertical after roll then pitch: cos(tilt) = cos(roll) cos(pitch)
    tilt = math.degrees(math.acos(math.cos(math.radians(ROLL_DEG)) * math.cos(math.radians(PITCH_DEG))))
    print(f"tilt_deg: {tilt:.1f}")
    print(f"wheel_max_rpm: {KV_RPM_PER_V * BUS_V:.0f}")
    print(f"table1_decay_last: {TABLE1_X[-3] / TABLE1_X[-2]:.2f}")
    # z as a multiple of x at every time, and the spread of that multiple over the six columns
    ratios = [z / x for x, z in zip(TABLE1_X, TABLE1_Z)]
    print(f"table1_z_over_x: {sum(ratios) / len(ratios):.3f} {max(ratios) - min(ratios):.4f}")
    # an initial z error that fits it, the x error's 2000 nT scaled by that multiple
    print(f"table1_z_initial_nT: {abs(sum(ratios) / len(ratios)) * 2000.0:.0f}")
    xy = [(x / 2000.0) / (y / 3000.0) for x, y in zip(TABLE1_X, TABLE1_Y)]
    print(f"table1_x2000_over_y3000_spread_pct: {100.0 * (max(xy) - min(xy)):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
