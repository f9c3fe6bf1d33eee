/**
 * @file hal.h
 * @brief The hardware layer an integrator provides to the example OBC loop
 *        (obc_main.c). Nothing here is part of libadcs.
 */
#ifndef EXAMPLE_HAL_H
#define EXAMPLE_HAL_H

#include "adcs/adcs.h"

/**
 * The configuration to fly: the board's stored table, or one loaded from the ground or the test
 * bench. cfg holds adcs_config_defaults() on entry; return true with cfg filled, or false to fly it as is.
 */
bool hal_read_config(adcs_config_t *cfg);

/** Block until the next 10 Hz control tick; return the UTC time [s since J2000] of the tick. */
double hal_wait_for_tick(void);

/**
 * Fill the samples: gyro [rad/s], accelerometer [m/s^2], magnetometer [nT], Sun unit vector, all in
 * body components, wheel speeds [rad/s], each with its sample time and validity flag.
 */
void hal_read_sensors(adcs_input_t *in);

/** A ground command, if one arrived since the last tick (return true and fill it). */
bool hal_poll_command(adcs_command_t *cmd);

/** Command the wheel drivers [N m], ADCS_WHEELS_MAX values (unused wheels get 0). */
void hal_write_wheels(const double *torque_Nm);

/** Send telemetry to the ground. */
void hal_publish_telemetry(const adcs_output_t *out);

#endif /* EXAMPLE_HAL_H */
