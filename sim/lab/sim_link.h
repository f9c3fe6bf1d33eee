/**
 * @file sim_link.h
 * @brief The command link's security: the pre-shared key, the authentication
 *        tag of a ground command, the OBC's gate (tag, then sequence number) and
 *        the OBC node's link counters. Host only (libsodium).
 *
 * The tag is libsodium's crypto_auth (HMAC-SHA-512-256) over the message's LCM
 * encoding with the tag field all zero: every field, and the type's fingerprint,
 * is covered. The key file holds the 32-byte key as 64 hexadecimal digits (an
 * optional newline after them, nothing else); `adcs-ground keygen FILE` writes
 * one. A command passes the gate when its tag verifies and its seq is greater
 * than that of every command passed before (a replay, or an old command, is
 * refused). The gate does not judge the values: the executive's command gate
 * does, in the step that applies it, and the acknowledgement carries its result.
 */
#ifndef SIM_LINK_H
#define SIM_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs_cmd_ack_t.h"
#include "adcs_ground_cmd_t.h"

#define SIM_LINK_KEY_BYTES 32U /**< crypto_auth_KEYBYTES */

/** A link-level result: negative, so that it never collides with an adcs_cmd_result_t. */
typedef enum {
    SIM_LINK_PASSED = 0,        /**< passed the link's gate (the executive judges it next) */
    SIM_LINK_NO_KEY = -1,       /**< the OBC has no key: it refuses every command */
    SIM_LINK_BAD_TAG = -2,      /**< the tag does not verify under the key */
    SIM_LINK_REPLAYED = -3,     /**< seq not greater than the last command passed: replayed or old */
    SIM_LINK_MALFORMED = -4,    /**< the message could not be decoded (truncated, wrong type, bad length) */
    SIM_LINK_BUSY = -5,         /**< a command already waits for the next step (one per step) */
    SIM_LINK_STEP_REFUSED = -6  /**< the step that was to apply it was refused (adcs_step's time checks) */
} sim_link_result_t;

/** The OBC's command gate. */
typedef struct {
    uint8_t key[SIM_LINK_KEY_BYTES]; /**< the pre-shared key */
    bool have_key;                   /**< false: every command is refused (SIM_LINK_NO_KEY) */
    int64_t last_seq;                /**< the seq of the last command passed (INT64_MIN: none yet) */
} sim_link_t;

/** The OBC node's counters, sent in telemetry (the link_ fields of telemetry_t). */
typedef struct {
    int32_t cmd_passed;        /**< commands passed to the executive */
    int32_t cmd_no_key;        /**< refused: no key */
    int32_t cmd_bad_tag;       /**< refused: wrong tag */
    int32_t cmd_replayed;      /**< refused: replayed or old seq */
    int32_t cmd_malformed;     /**< refused: could not be decoded */
    int32_t cmd_busy;          /**< refused: one already waiting */
    int32_t samples_malformed; /**< sensor samples that could not be decoded, or ahead of the last by a gap
                                    that their time does not span or the executive would not step across */
    int32_t samples_lost;      /**< sensor samples never received (gaps in seq) */
    int32_t samples_late;      /**< sensor samples older than the last step, dropped */
    int32_t steps_refused;     /**< steps adcs_step() refused */
} sim_link_counters_t;

/**
 * @brief Read a key file.
 * @param[in]  path the file: 64 hexadecimal digits, optionally a newline
 * @param[out] key  the key (untouched on failure)
 * @return 0, or -1 with the reason in err
 */
int sim_link_key_load(const char *path, uint8_t key[SIM_LINK_KEY_BYTES], char *err, size_t err_len);

/** Write a new random key to path (mode 0600; an existing file is not overwritten). @return 0, or -1 */
int sim_link_key_generate(const char *path, char *err, size_t err_len);

/** Set the tag of msg under key. @return 0, or -1 (the message does not encode) */
int sim_link_sign(adcs_ground_cmd_t *msg, const uint8_t key[SIM_LINK_KEY_BYTES]);

/**
 * @brief Sign an acknowledgement: its tag over every other field (crypto_auth), so that the ground
 *        and the table take only the OBC's own (a forged "accepted" was reported as accepted).
 * @return 0, or -1 for one too long to encode (its text beyond 197 characters)
 */
int sim_link_sign_ack(adcs_cmd_ack_t *msg, const uint8_t key[SIM_LINK_KEY_BYTES]);

/** @return whether an acknowledgement's tag verifies with key */
bool sim_link_ack_verifies(const adcs_cmd_ack_t *msg, const uint8_t key[SIM_LINK_KEY_BYTES]);

/** A gate with the key, or without one (key NULL: every command refused). */
void sim_link_init(sim_link_t *gate, const uint8_t *key);

/**
 * @brief The gate: the key, then the tag, then the seq. Only a command that passes
 *        moves last_seq.
 * @return SIM_LINK_PASSED, SIM_LINK_NO_KEY, SIM_LINK_BAD_TAG or SIM_LINK_REPLAYED
 */
sim_link_result_t sim_link_check(sim_link_t *gate, const adcs_ground_cmd_t *msg);

/** Add by >= 0 to a counter that saturates at INT32_MAX instead of overflowing (hostile input drives them). */
void sim_link_add(int32_t *c, int64_t by);

/** Count a refusal (or a pass) in the counters. */
void sim_link_count(sim_link_counters_t *c, sim_link_result_t r);

/** A command result in words: an adcs_cmd_result_t (>= 0) or a sim_link_result_t (< 0). */
const char *sim_link_reason(int result);

#endif /* SIM_LINK_H */
