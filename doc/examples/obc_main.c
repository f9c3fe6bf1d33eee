/**
 * @file obc_main.c
 * @brief A minimal OBC main loop around libadcs: read the sensors through the
 *        integrator's HAL (hal.h), call adcs_step() at 10 Hz, write the wheel
 *        commands, publish telemetry. Built for the Cortex-M7 by `make cross`
 *        (build/m7/example_obc.elf, with the stub HAL of hal_stub.c).
 */
#include <string.h>

#include "adcs/adcs.h"
#include "hal.h"

/* The executive's state: about 4 KB, caller-owned; static here so it is not on the stack. */
static adcs_t g_adcs;

int main(void)
{
    adcs_config_t cfg;
    adcs_config_field_t bad = ADCS_CFG_OK;
    const double zero[ADCS_WHEELS_MAX] = {0.0};
    unsigned refused = 0U;

    adcs_config_defaults(&cfg); /* the paper's table at ITU; adjust the site, J, wheels here */
    (void)hal_read_config(&cfg); /* or the board's own table */
    if (adcs_init(&g_adcs, &cfg, &bad) != ADCS_OK) {
        /* a configuration error is a build-time mistake: never fly it; `bad` names the field */
        hal_write_wheels(zero);
        return 1;
    }
    for (;;) {
        adcs_input_t in;
        adcs_output_t out;

        (void)memset(&in, 0, sizeof(in));
        in.t_s = hal_wait_for_tick();
        hal_read_sensors(&in);
        in.has_command = hal_poll_command(&in.command);
        if (adcs_step(&g_adcs, &in, &out) == ADCS_OK) {
            refused = 0U;
            hal_write_wheels(out.wheel_torque_Nm);
            hal_publish_telemetry(&out);
        } else {
            /* the clock did not advance, or jumped: nothing changed inside; no torque. A clock
             * that was set stays refused for good, so after a second of it start a new time base */
            hal_write_wheels(zero);
            refused++;
            if (refused >= 10U) {
                (void)adcs_resync_time(&g_adcs);
                refused = 0U;
            }
        }
    }
}
