/**
 * @file hal_stub.c
 * @brief A stand-in HAL so that the example OBC loop links for the M7: a
 *        level, resting table. Replace every function with the board's drivers.
 */
#include <string.h>

#include "hal.h"

static double g_t_s = 7.7e8; /* 2024-05-25 in UTC seconds since J2000 */

bool hal_read_config(adcs_config_t *cfg)
{
    (void)cfg;
    return false; /* the defaults */
}

double hal_wait_for_tick(void)
{
    g_t_s += 0.1;
    return g_t_s;
}

void hal_read_sensors(adcs_input_t *in)
{
    in->accel_B_mps2 = adcs_vec3(0.0, 0.0, -9.80665);
    in->mag_B_nT = adcs_vec3(24605.0, 2577.0, 41181.0);
    in->sun_B = adcs_vec3(0.0, 0.0, -1.0);
    in->gyro_t_s = in->t_s;
    in->accel_t_s = in->t_s;
    in->mag_t_s = in->t_s;
    in->sun_t_s = in->t_s;
    in->wheel_t_s = in->t_s;
    in->gyro_valid = true;
    in->accel_valid = true;
    in->mag_valid = true;
    in->sun_valid = true;
    in->wheel_valid = true;
}

bool hal_poll_command(adcs_command_t *cmd)
{
    (void)memset(cmd, 0, sizeof(*cmd));
    return false;
}

void hal_write_wheels(const double *torque_Nm)
{
    (void)torque_Nm;
}

void hal_publish_telemetry(const adcs_output_t *out)
{
    (void)out;
}

/** The board's end of main() (test/target/startup.c calls it): stop here. */
void target_exit(int status);
void target_exit(int status)
{
    (void)status;
    for (;;) {
    }
}
