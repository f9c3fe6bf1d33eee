/**
 * @file sim_link.h
 * @brief The link's security: the pre-shared key, the authentication tag every
 *        message carries, the sessions that bind messages to one OBC boot and
 *        one table run, the OBC's command gate and the OBC node's link
 *        counters. Host only (libsodium).
 *
 * Tags. Every message type ends in `byte tag[32]`: libsodium's crypto_auth
 * (HMAC-SHA-512-256) under the lab's key over the message's LCM encoding with
 * the tag's 32 bytes all zero, so every field and the type's fingerprint are
 * covered (a message of one type never verifies as another). One key per lab:
 * the key file holds the 32-byte key as 64 hexadecimal digits (an optional
 * newline after them, nothing else; mode 0600); `adcs-ground keygen FILE` writes
 * one. The table, the OBC and the ground need it; a node takes nothing from the
 * wire whose tag does not verify, and counts it.
 *
 * Sessions. The OBC draws a random session number (1..2^63-1) at start and
 * announces it in its telemetry (obc_session). A table run draws its own
 * (table_session), waits for telemetry that verifies, and binds each of its
 * samples to the pair (its table_session, the obc_session it heard). The OBC
 * takes a sample of the run it serves, or one that presents its current
 * obc_session: that admits a new run, the executive restarts as at boot, the
 * command gate starts afresh and the OBC draws a new obc_session at once, so
 * the one a run was admitted under is never accepted to admit another. Every
 * other sample (recorded in an earlier run or boot, or from a table that has
 * not heard this OBC) is refused; a signed command that presents the current
 * obc_session admits its run in the same way (a run's first command goes out
 * before its first sample). Actuator commands, telemetry and truth carry
 * the run's table_session and the table takes only its own run's; a ground
 * command carries the table_session of the run it is for (telemetry says which)
 * and passes only in that run, its seq greater than that of every command
 * passed in the run before (telemetry's cmd_last_seq). Nothing recorded in one
 * run is accepted in another, nor after an OBC restart.
 *
 * The gate does not judge a command's values: the executive's command gate
 * does, in the step that applies it, and the acknowledgement carries its
 * result.
 */
#ifndef SIM_LINK_H
#define SIM_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "adcs_cmd_ack_t.h"
#include "adcs_ground_cmd_t.h"

#define SIM_LINK_KEY_BYTES 32U /**< crypto_auth_KEYBYTES */
#define SIM_LINK_TAG_BYTES 32U /**< crypto_auth_BYTES: the tag field that ends every message */

/** A link-level result: negative, so that it never collides with an adcs_cmd_result_t. */
typedef enum {
    SIM_LINK_PASSED = 0,        /**< passed the link's gate (the executive judges it next) */
    SIM_LINK_SESSION = -1,      /**< not for the table run the OBC serves (another run's, or the OBC idles) */
    SIM_LINK_BAD_TAG = -2,      /**< the tag does not verify under the key */
    SIM_LINK_REPLAYED = -3,     /**< seq not greater than the last command passed: replayed or old */
    SIM_LINK_MALFORMED = -4,    /**< the message could not be decoded (truncated, wrong type, bad length) */
    SIM_LINK_BUSY = -5,         /**< a command already waits for the next step (one per step) */
    SIM_LINK_STEP_REFUSED = -6  /**< the step that was to apply it was refused (adcs_step's time checks) */
} sim_link_result_t;

/** The OBC's command gate. */
typedef struct {
    uint8_t key[SIM_LINK_KEY_BYTES]; /**< the pre-shared key */
    int64_t session;                 /**< the table run served (its table_session; 0: none, every command refused) */
    int64_t last_seq;                /**< the seq of the last command passed in it (0: none yet) */
} sim_link_t;

/** The OBC node's counters, sent in telemetry (the link_ fields of telemetry_t). */
typedef struct {
    int32_t cmd_passed;        /**< commands passed to the executive */
    int32_t cmd_session;       /**< refused: another session's (or the OBC idles) */
    int32_t cmd_bad_tag;       /**< refused: wrong tag */
    int32_t cmd_replayed;      /**< refused: replayed or old seq */
    int32_t cmd_malformed;     /**< refused: could not be decoded */
    int32_t cmd_busy;          /**< refused: one already waiting */
    int32_t samples_malformed; /**< sensor samples that could not be decoded, or ahead of the last by a gap
                                    that their time does not span or the executive would not step across */
    int32_t samples_lost;      /**< sensor samples never received (gaps in seq) */
    int32_t samples_late;      /**< sensor samples older than the last step, dropped */
    int32_t steps_refused;     /**< steps adcs_step() refused */
    int32_t samples_bad_tag;   /**< sensor samples whose tag does not verify */
    int32_t samples_session;   /**< sensor samples of another session: recorded, or a table the OBC has not admitted */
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

/** A ground command's sequence number: microseconds since 1970, or one above last_seq (the last one the OBC
 *  passed in the run, from its telemetry) when that is greater; the OBC refuses one not above its last. */
int64_t sim_link_command_seq(int64_t last_seq);

/** Random hex digits from the kernel's generator: (n - 1) / 2 bytes' worth, NUL-terminated, into out
 *  (n bytes, 3..65): adcs-ground serve's per-run access token. @return 0, or -1 */
int sim_link_random_hex(char *out, size_t n);

/**
 * @brief Sign an encoding in place: buf[0, len) is a message's LCM encoding, whose last field is
 *        its tag; the tag's bytes are set to crypto_auth over the encoding with them all zero.
 * @return 0, or -1 (len shorter than a tag)
 */
int sim_link_seal(uint8_t *buf, size_t len, const uint8_t key[SIM_LINK_KEY_BYTES]);

/** @return whether the tag that ends the encoding buf[0, len) verifies under key (buf untouched) */
bool sim_link_opens(const uint8_t *buf, size_t len, const uint8_t key[SIM_LINK_KEY_BYTES]);

/**
 * @brief What a node takes from the wire: a message its decoder read whole (decoded, the decoder's
 *        result, equal to len: no trailing bytes after the tag) whose tag verifies under key.
 */
bool sim_link_whole_and_signed(int decoded, const void *buf, size_t len, const uint8_t key[SIM_LINK_KEY_BYTES]);

/** @return a fresh session number, uniformly random in [1, INT64_MAX] (libsodium's generator) */
int64_t sim_link_new_session(void);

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

/** A gate with the key, serving no table run yet (every command refused until sim_link_begin). */
void sim_link_init(sim_link_t *gate, const uint8_t key[SIM_LINK_KEY_BYTES]);

/** The gate serves the table run session (0: none) from now on, with no command passed in it yet. */
void sim_link_begin(sim_link_t *gate, int64_t session);

/**
 * @brief The gate: the tag, then the session, then the seq. Only a command that passes
 *        moves last_seq.
 * @return SIM_LINK_PASSED, SIM_LINK_BAD_TAG, SIM_LINK_SESSION or SIM_LINK_REPLAYED
 */
sim_link_result_t sim_link_check(sim_link_t *gate, const adcs_ground_cmd_t *msg);

/** Add by >= 0 to a counter that saturates at INT32_MAX instead of overflowing (hostile input drives them). */
void sim_link_add(int32_t *c, int64_t by);

/** Count a refusal (or a pass) in the counters. */
void sim_link_count(sim_link_counters_t *c, sim_link_result_t r);

/** A command result in words: an adcs_cmd_result_t (>= 0) or a sim_link_result_t (< 0). */
const char *sim_link_reason(int result);

#endif /* SIM_LINK_H */
