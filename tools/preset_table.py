#!/usr/bin/env python3
"""Check sim/README.md's tables of figures (the sensor presets, the ideal sensors, the wheel motor, the
realistic disturbances) against the simulator's own.

Usage: preset_table.py BUILD_DIR

For each row of the table "Sensor presets (the datasheets)" (mpu6050 gyro, hmc5883l, fine Sun sensor,
...), runs `adcs-sim --scenario maneuver --set PRESET_KEY=PRESET --print-config` and compares every
number of the row's cells (rate, filter, noise, resolution, range, turn-on bias, scale factor and
cross-axis, bias instability) with the configuration in effect, converted to the key's unit, within
0.1% (the table rounds). A cell that names no number ("—") is checked to be zero or absent where the
simulator has a key for it. The other tables' figures are checked the same way against the configuration
of `--set setting=ideal` (the ideal sensors, the motor) or `--set setting=realistic` (the disturbances).
Exit 1, naming the row, the cell and both values, when one differs.
"""
import math
import re
import subprocess
import sys

DEG = math.pi / 180.0
G = 9.80665

# the unit words of the table's cells, as factors to the keys' SI units
UNITS = [
    (r"°/s/√Hz", DEG), (r"µg/√Hz", G * 1e-6), (r"°/s", DEG), (r"°/h", DEG / 3600.0), (r"kHz", 1e3), (r"Hz", 1.0),
    (r"mg", G * 1e-3), (r"mG", 100.0), (r"µT", 1e3), (r"nT", 1.0), (r"G", 1e5), (r"g", G), (r"%", 1.0), (r"°", 1.0),
]


def quantity(text):
    """The first number of a cell with its unit, in SI (a fraction a/b is a/b); None when it has none."""
    text = text.replace("−", "-").replace(",", "")
    m = re.search(r"(\d+(?:\.\d+)?)\s*/\s*(\d+(?:\.\d+)?)\s*(\S+)", text)
    if m:
        value, unit = float(m.group(1)) / float(m.group(2)), m.group(3)
    else:
        m = re.search(r"(\d+(?:\.\d+)?(?:e-?\d+)?)\s*(°/s/√Hz|µg/√Hz|°/s|°/h|kHz|Hz|mg|mG|µT|nT|G|g|%|°)", text)
        if not m:
            return None
        value, unit = float(m.group(1)), m.group(2)
    for word, factor in UNITS:
        if unit.startswith(word):
            return value * factor
    return None


# each kind of row: the preset's key, and (column, the simulator's key, the factor from the cell's SI quantity)
KINDS = {
    "gyro": ("imu", [(1, "gyro_rate_hz", 1.0), (2, "gyro_dlpf_hz", 1.0), (3, "gyro_noise_density_radps_rthz", 1.0),
                     (4, "gyro_lsb_radps", 1.0), (5, "gyro_range_radps", 1.0), (6, "gyro_turn_on_bias_radps", 1.0),
                     (8, "gyro_bias_instability_radps", 1.0)]),
    "accelerometer": ("imu", [(1, "accel_rate_hz", 1.0), (2, "accel_dlpf_hz", 1.0),
                              (3, "accel_noise_density_mps2_rthz", 1.0), (4, "accel_lsb_mps2", 1.0),
                              (5, "accel_range_mps2", 1.0), (6, "accel_turn_on_bias_mps2", 1.0)]),
    "": ("magnetometer", [(1, "mag_rate_hz", 1.0), (3, "mag_noise_nT", 1.0), (4, "mag_lsb_nT", 1.0),
                          (5, "mag_range_nT", 1.0), (6, "mag_turn_on_bias_nT", 1.0)]),
    "Sun sensor": ("sun_sensor", [(1, "sun_rate_hz", 1.0), (3, "sun_noise_rad", DEG), (5, "sun_fov_deg", 1.0)]),
}


def config(build, key, preset):
    out = subprocess.run([f"{build}/bin/adcs-sim", "--scenario", "maneuver", "--set", f"{key}={preset}",
                          "--print-config"], capture_output=True, text=True, check=True).stdout
    values = {}
    for line in out.splitlines():
        m = re.match(r"^(\w+) = (.*)$", line)
        if m:
            try:
                values[m.group(1)] = float(m.group(2).split()[0])
            except ValueError:
                pass
    return values


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if sys.argv[1:2] in (["-h"], ["--help"]) else 2
    build = sys.argv[1]
    text = open("sim/README.md", encoding="utf-8").read()
    section = text[text.index("## Sensor presets"):text.index("## The table's disturbances")]
    rows = [l for l in section.splitlines() if l.startswith("| `")]
    bad = 0
    checked = 0
    for row in rows:
        cells = [c.strip() for c in row.strip().strip("|").split("|")]
        name = cells[0].strip("`").split("`")[0]
        kind = cells[0].split("`")[-1].strip()
        key, columns = KINDS[kind]
        kind = kind or "magnetometer"
        cfg = config(build, key, name)
        for col, k, scale in columns:
            cell = cells[col]
            if "√2 ×" in cell or "2¹⁶" in cell:
                continue  # a cell the table states as a formula (the ADIS16470's VRW, a 32-bit resolution)
            q = quantity(cell)
            want = cfg.get(k)
            if want is None:
                ok, said = False, "a key the simulator does not have"
            elif q is None:
                ok, said = (cell in ("—", "-")) and want == 0.0, cell
            else:
                ok, said = abs(q * scale - want) <= 1e-3 * max(abs(want), 1e-300), f"{q * scale:.6g}"
            checked += 1
            if not ok:
                print(f"preset_table: sim/README.md, {name} {kind}: '{cell}' is {said}, the simulator's {k} is {want}")
                bad += 1
        if kind != "Sun sensor":
            # "±3 %, ±2 %" is the scale factor and the cross-axis; "cross-axis 0.2 %" the cross-axis alone
            pcts = re.findall(r"±?(\d+(?:\.\d+)?) %", cells[7])
            prefix = columns[0][1].split("_")[0] + "_"
            keys = [prefix + "cross_axis_pct"] if cells[7].startswith("cross-axis") else [prefix + "scale_error_pct",
                                                                                         prefix + "cross_axis_pct"]
            for k, v in zip(keys, pcts):
                checked += 1
                if abs(float(v) - cfg[k]) > 1e-9:
                    print(f"preset_table: sim/README.md, {name} {kind}: '{cells[7]}' says {v}, the simulator's {k} is {cfg[k]:g}")
                    bad += 1
    # the other tables of figures: (section, the row's first cell, the cell, the key, the setting, the factor)
    others = [
        ("## The wheel motor", "torque constant k_t", 1, "motor_kt_NmpA", "ideal", 1e-3, r"= ([\d.]+) mN m/A"),
        ("## The wheel motor", "supply", 1, "motor_bus_V", "ideal", 1.0, None),
        ("## The wheel motor", "winding resistance", 1, "motor_resistance_ohm", "ideal", 1e-3, None),
        ("## The wheel motor", "current limit", 1, "motor_current_max_A", "ideal", 1.0, None),
        ("## The wheel motor", "rotor inertia", 1, "wheel_inertia_kgm2", "ideal", 1.0, None),
        ("## The wheel motor", "torque response", 1, "motor_time_constant_s", "ideal", 1e-3, None),
        ("## The wheel motor", "viscous friction", 1, "wheel_viscous_Nmsprad", "ideal", 1.0, None),
        ("## The wheel motor", "Coulomb friction", 1, "wheel_coulomb_Nm", "ideal", 1.0, None),
        ("## The wheel motor", "Coulomb friction", 1, "wheel_coulomb_smooth_radps", "ideal", 1.0, r"over ([\d.]+) rad/s"),
        ("## The wheel motor", "tachometer", 1, "tach_quantum_rpm", "ideal", 1.0, None),
        ("## The wheel motor", "tachometer", 1, "tach_rate_hz", "ideal", 1.0, r"([\d.]+) Hz"),
        ("## Sensor defaults", "gyro", 1, "gyro_rate_hz", "ideal", 1.0, None),
        ("## Sensor defaults", "gyro", 2, "gyro_noise_radps", "ideal", 1.0, None),
        ("## Sensor defaults", "gyro", 3, "gyro_lsb_radps", "ideal", 1.0, r"([\d.e-]+) rad/s LSB"),
        ("## Sensor defaults", "gyro", 3, "gyro_range_radps", "ideal", 1.0, r"±([\d.]+) rad/s"),
        ("## Sensor defaults", "accelerometer", 1, "accel_rate_hz", "ideal", 1.0, None),
        ("## Sensor defaults", "accelerometer", 2, "accel_noise_mps2", "ideal", 1.0, None),
        ("## Sensor defaults", "magnetometer", 1, "mag_rate_hz", "ideal", 1.0, None),
        ("## Sensor defaults", "magnetometer", 2, "mag_noise_nT", "ideal", 1.0, None),
        ("## Sensor defaults", "Sun sensor", 1, "sun_rate_hz", "ideal", 1.0, None),
        ("## Sensor defaults", "Sun sensor", 2, "sun_noise_rad", "ideal", 1.0, None),
        ("## Sensor defaults", "Sun sensor", 3, "sun_fov_deg", "ideal", 1.0, r"beyond ([\d.]+)°"),
        ("## The table's disturbances", "`drag_Nms2`", 1, "drag_Nms2", "realistic", 1.0, None),
        ("## The table's disturbances", "`bearing_torque_Nm`", 1, "bearing_torque_Nm", "realistic", 1.0, None),
        ("## The table's disturbances", "`wheel_mag_nT_per_A`", 1, "wheel_mag_nT_per_A", "realistic", 1.0, None),
        ("## The table's disturbances", "`motor_deadband_rpm`", 1, "motor_deadband_rpm", "realistic", 1.0, None),
        ("## The table's disturbances", "`motor_deadband_rpm`", 1, "motor_deadband_gain", "realistic", 1.0, r", ([\d.]+)$"),
        ("## The table's disturbances", "`wheel_coulomb_smooth_radps`", 1, "wheel_coulomb_smooth_radps", "realistic", 1.0, None),
        ("## The table's disturbances", "`wheel_coulomb_Nm`", 1, "wheel_coulomb_Nm", "realistic", 1.0, None),
        ("## The table's disturbances", "`wheel_coulomb_Nm`", 1, "wheel_viscous_Nmsprad", "realistic", 1.0, r", ([\d.e-]+) N m s/rad"),
    ]
    cfgs = {}
    for head, first, col, key, setting, factor, pattern in others:
        part = text[text.index(head):]
        part = part[:part.index("\n## ", 4)] if "\n## " in part[4:] else part
        row = next((l for l in part.splitlines() if l.startswith("| " + first + " |") or l.startswith("| " + first + ", ")), None)
        if setting not in cfgs:
            cfgs[setting] = config(build, "setting", setting)
        want = cfgs[setting].get(key)
        checked += 1
        if row is None or want is None:
            print(f"preset_table: sim/README.md, {head[3:]}: no row '{first}' or no key {key}")
            bad += 1
            continue
        cell = [c.strip() for c in row.strip().strip("|").split("|")][col]
        m = re.search(pattern, cell) if pattern else re.search(r"([\d.]+(?:e-?\d+)?)", cell)
        said = float(m.group(1)) * factor if m else None
        if said is None or abs(said - want) > 1e-3 * max(abs(want), 1e-300):
            print(f"preset_table: sim/README.md, {head[3:]}, {first}: '{cell}' is {said}, the simulator's {key} is {want:.6g}")
            bad += 1
    print(f"preset_table: {len(rows)} presets and {len(others)} other figures, {checked} checked, {bad} differ")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
