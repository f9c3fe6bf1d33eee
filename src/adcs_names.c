/**
 * @file adcs_names.c
 * @brief The names of modes, estimators, health bits and statuses, and the version, for messages
 *        and logs (adcs.h). Switches, not tables of pointers: a pointer table is relocated data.
 */
#include "adcs/adcs.h"

const char *adcs_mode_name(adcs_mode_t mode)
{
    const char *name;

    switch (mode) {
    case ADCS_MODE_STANDBY: name = "standby"; break;
    case ADCS_MODE_RATE_DAMP: name = "rate_damp"; break;
    case ADCS_MODE_POINT: name = "point"; break;
    case ADCS_MODE_SAFE: name = "safe"; break;
    case ADCS_MODE_BALANCE: name = "balance"; break;
    default: name = "?"; break;
    }
    return name;
}

const char *adcs_estimator_name(adcs_estimator_t estimator)
{
    const char *name;

    switch (estimator) {
    case ADCS_EST_SVD_EKF: name = "svd_ekf"; break;
    case ADCS_EST_CONV_EKF: name = "conv_ekf"; break;
    case ADCS_EST_MEKF: name = "mekf"; break;
    default: name = "?"; break;
    }
    return name;
}

const char *adcs_health_bit_name(uint32_t bit)
{
    const char *name;

    switch (bit) {
    case ADCS_HEALTH_GYRO_OK: name = "gyro_ok"; break;
    case ADCS_HEALTH_ACCEL_OK: name = "accel_ok"; break;
    case ADCS_HEALTH_MAG_OK: name = "mag_ok"; break;
    case ADCS_HEALTH_SUN_OK: name = "sun_ok"; break;
    case ADCS_HEALTH_WHEELS_OK: name = "wheels_ok"; break;
    case ADCS_HEALTH_ESTIMATE_OK: name = "estimate_ok"; break;
    case ADCS_HEALTH_SVD_DEGENERATE: name = "svd_degenerate"; break;
    case ADCS_HEALTH_TORQUE_LIMITED: name = "torque_limited"; break;
    case ADCS_HEALTH_GYRO_CALIBRATED: name = "gyro_calibrated"; break;
    case ADCS_HEALTH_WHEEL_FAILED: name = "wheel_failed"; break;
    case ADCS_HEALTH_BALANCED: name = "balanced"; break;
    case ADCS_HEALTH_BALANCE_FAILED: name = "balance_failed"; break;
    case ADCS_HEALTH_STAMP_REFUSED: name = "stamp_refused"; break;
    default: name = "?"; break;
    }
    return name;
}

const char *adcs_status_name(adcs_status_t status)
{
    const char *name;

    switch (status) {
    case ADCS_OK: name = "ok"; break;
    case ADCS_ERR_NULL: name = "null"; break;
    case ADCS_ERR_NANINF: name = "naninf"; break;
    case ADCS_ERR_RANGE: name = "range"; break;
    case ADCS_ERR_SINGULAR: name = "singular"; break;
    case ADCS_ERR_DEGENERATE: name = "degenerate"; break;
    case ADCS_ERR_NOT_INIT: name = "not_init"; break;
    default: name = "?"; break;
    }
    return name;
}

const char *adcs_version(void)
{
    return ADCS_VERSION;
}
