/**
 * @file sim_link.c
 * @brief The link's key, tags, sessions and command gate (see sim_link.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "sim_link.h"

#include <errno.h>
#include <fcntl.h>
#include <sodium.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* the largest encoding of a tagged message: adcs_ground_cmd_t (fixed size), adcs_cmd_ack_t with a
 * text of up to 197 characters (67 bytes besides it) */
#define SIM_LINK_MSG_MAX 264

static int hex_digit(int c)
{
    int v = -1;
    if ((c >= '0') && (c <= '9')) {
        v = c - '0';
    } else if ((c >= 'a') && (c <= 'f')) {
        v = (c - 'a') + 10;
    } else if ((c >= 'A') && (c <= 'F')) {
        v = (c - 'A') + 10;
    } else {
        v = -1;
    }
    return v;
}

int sim_link_key_load(const char *path, uint8_t key[SIM_LINK_KEY_BYTES], char *err, size_t err_len)
{
    char text[2U * SIM_LINK_KEY_BYTES + 3U];
    uint8_t k[SIM_LINK_KEY_BYTES];
    size_t n;
    size_t i;
    struct stat st;
    ssize_t got;
    /* not blocking: a FIFO given as the key would wait for a writer for ever */
    int fd = open(path, O_RDONLY | O_NONBLOCK);

    if (fd < 0) {
        (void)snprintf(err, err_len, "%s: %s", path, strerror(errno));
        return -1;
    }
    if ((fstat(fd, &st) != 0) || !S_ISREG(st.st_mode)) {
        (void)close(fd);
        (void)snprintf(err, err_len, "%s: not a regular file", path);
        return -1;
    }
    if ((st.st_mode & (mode_t)(S_IRWXG | S_IRWXO)) != 0U) {
        (void)close(fd);
        (void)snprintf(err, err_len, "%s: the key is open to others (mode %03o): chmod 600 it", path,
                       (unsigned)(st.st_mode & 0777U));
        return -1;
    }
    got = read(fd, text, sizeof(text));
    (void)close(fd);
    n = (got > 0) ? (size_t)got : 0U;
    if ((n == (2U * SIM_LINK_KEY_BYTES) + 1U) && (text[n - 1U] == '\n')) {
        n--;
    }
    if (n != (2U * SIM_LINK_KEY_BYTES)) {
        (void)snprintf(err, err_len, "%s: a key file holds exactly %u hexadecimal digits", path,
                       2U * SIM_LINK_KEY_BYTES);
        return -1;
    }
    for (i = 0U; i < SIM_LINK_KEY_BYTES; i++) {
        int hi = hex_digit((unsigned char)text[2U * i]);
        int lo = hex_digit((unsigned char)text[(2U * i) + 1U]);
        if ((hi < 0) || (lo < 0)) {
            (void)snprintf(err, err_len, "%s: not a hexadecimal digit at offset %zu", path, 2U * i);
            return -1;
        }
        k[i] = (uint8_t)((hi << 4) | lo);
    }
    (void)memcpy(key, k, sizeof(k));
    sodium_memzero(k, sizeof(k));
    return 0;
}

int sim_link_key_generate(const char *path, char *err, size_t err_len)
{
    uint8_t k[SIM_LINK_KEY_BYTES];
    char text[2U * SIM_LINK_KEY_BYTES + 1U];
    size_t i;
    int fd;
    int rc = 0;

    if (sodium_init() < 0) {
        (void)snprintf(err, err_len, "libsodium could not be initialised");
        return -1;
    }
    fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0) {
        (void)snprintf(err, err_len, "%s: %s", path, strerror(errno));
        return -1;
    }
    crypto_auth_keygen(k);
    for (i = 0U; i < SIM_LINK_KEY_BYTES; i++) {
        (void)snprintf(&text[2U * i], 3U, "%02x", k[i]);
    }
    text[2U * SIM_LINK_KEY_BYTES] = '\n';
    if (write(fd, text, sizeof(text)) != (ssize_t)sizeof(text)) {
        (void)snprintf(err, err_len, "%s: write failed", path);
        rc = -1;
    }
    if (close(fd) != 0) {
        rc = -1;
    }
    sodium_memzero(k, sizeof(k));
    sodium_memzero(text, sizeof(text));
    return rc;
}

/* the tag of buf[0, len) with its last SIM_LINK_TAG_BYTES taken as zero, into tag (len >= the tag) */
static void tag_of(const uint8_t *buf, size_t len, const uint8_t key[SIM_LINK_KEY_BYTES],
                   uint8_t tag[crypto_auth_BYTES])
{
    static const uint8_t ZERO[SIM_LINK_TAG_BYTES] = {0U};
    crypto_auth_hmacsha512256_state st;

    (void)crypto_auth_hmacsha512256_init(&st, key, SIM_LINK_KEY_BYTES);
    (void)crypto_auth_hmacsha512256_update(&st, buf, (unsigned long long)(len - SIM_LINK_TAG_BYTES));
    (void)crypto_auth_hmacsha512256_update(&st, ZERO, sizeof(ZERO));
    (void)crypto_auth_hmacsha512256_final(&st, tag);
    sodium_memzero(&st, sizeof(st));
}

int sim_link_seal(uint8_t *buf, size_t len, const uint8_t key[SIM_LINK_KEY_BYTES])
{
    uint8_t tag[crypto_auth_BYTES];

    if (len < SIM_LINK_TAG_BYTES) {
        return -1;
    }
    tag_of(buf, len, key, tag);
    (void)memcpy(&buf[len - SIM_LINK_TAG_BYTES], tag, sizeof(tag));
    return 0;
}

bool sim_link_opens(const uint8_t *buf, size_t len, const uint8_t key[SIM_LINK_KEY_BYTES])
{
    uint8_t tag[crypto_auth_BYTES];

    if (len < SIM_LINK_TAG_BYTES) {
        return false;
    }
    tag_of(buf, len, key, tag);
    return crypto_verify_32(tag, &buf[len - SIM_LINK_TAG_BYTES]) == 0;
}

bool sim_link_whole_and_signed(int decoded, const void *buf, size_t len, const uint8_t key[SIM_LINK_KEY_BYTES])
{
    return (decoded >= 0) && ((size_t)decoded == len) && sim_link_opens(buf, len, key);
}

/* seal an encoding of len bytes (< 0: it did not encode) and copy its tag into tag_out; 0, or -1 */
static int seal_into(uint8_t *buf, int len, const uint8_t key[SIM_LINK_KEY_BYTES], uint8_t *tag_out)
{
    if ((len < 0) || (sim_link_seal(buf, (size_t)len, key) != 0)) {
        return -1;
    }
    (void)memcpy(tag_out, &buf[(size_t)len - SIM_LINK_TAG_BYTES], SIM_LINK_TAG_BYTES);
    return 0;
}

int sim_link_random_hex(char *out, size_t n)
{
    uint8_t r[32];
    size_t i;

    if ((n < 3U) || (((n - 1U) / 2U) > sizeof(r)) || (sodium_init() < 0)) {
        return -1;
    }
    randombytes_buf(r, (n - 1U) / 2U);
    for (i = 0U; i < ((n - 1U) / 2U); i++) {
        (void)snprintf(&out[2U * i], 3U, "%02x", r[i]);
    }
    out[2U * ((n - 1U) / 2U)] = '\0';
    sodium_memzero(r, sizeof(r));
    return 0;
}

int64_t sim_link_command_seq(int64_t last_seq)
{
    struct timespec ts;
    int64_t seq;

    (void)clock_gettime(CLOCK_REALTIME, &ts);
    seq = ((int64_t)ts.tv_sec * 1000000) + (ts.tv_nsec / 1000);
    if ((last_seq >= seq) && (last_seq < INT64_MAX)) {
        seq = last_seq + 1; /* one passed before is newer than this clock: above it */
    }
    return seq;
}

int64_t sim_link_new_session(void)
{
    uint64_t r = 0U;

    if (sodium_init() < 0) {
        /* randombytes_buf still draws from the kernel's generator */
    }
    while ((r & (uint64_t)INT64_MAX) == 0U) {
        randombytes_buf(&r, sizeof(r));
    }
    return (int64_t)(r & (uint64_t)INT64_MAX);
}

/* a command's encoding into buf (SIM_LINK_MSG_MAX); its length, or -1 */
static int cmd_encoding(const adcs_ground_cmd_t *msg, uint8_t *buf)
{
    int len = adcs_ground_cmd_t_encoded_size(msg);

    return ((len <= 0) || (len > SIM_LINK_MSG_MAX)) ? -1 : adcs_ground_cmd_t_encode(buf, 0, len, msg);
}

int sim_link_sign(adcs_ground_cmd_t *msg, const uint8_t key[SIM_LINK_KEY_BYTES])
{
    uint8_t buf[SIM_LINK_MSG_MAX];

    return seal_into(buf, cmd_encoding(msg, buf), key, msg->tag);
}

void sim_link_init(sim_link_t *gate, const uint8_t key[SIM_LINK_KEY_BYTES])
{
    (void)memset(gate, 0, sizeof(*gate));
    (void)memcpy(gate->key, key, SIM_LINK_KEY_BYTES);
}

void sim_link_begin(sim_link_t *gate, int64_t session)
{
    gate->session = session;
    gate->last_seq = 0;
}

sim_link_result_t sim_link_check(sim_link_t *gate, const adcs_ground_cmd_t *msg)
{
    uint8_t buf[SIM_LINK_MSG_MAX];
    sim_link_result_t r = SIM_LINK_PASSED;
    int len = cmd_encoding(msg, buf);

    if ((len < 0) || !sim_link_opens(buf, (size_t)len, gate->key)) {
        r = SIM_LINK_BAD_TAG;
    } else if ((gate->session == 0) || (msg->session != gate->session)) {
        r = SIM_LINK_SESSION;
    } else if (msg->seq <= gate->last_seq) {
        r = SIM_LINK_REPLAYED;
    } else {
        gate->last_seq = msg->seq;
    }
    return r;
}

void sim_link_add(int32_t *c, int64_t by)
{
    *c = ((by < 0) || (by > ((int64_t)INT32_MAX - (int64_t)*c))) ? INT32_MAX : (int32_t)(*c + by);
}

void sim_link_count(sim_link_counters_t *c, sim_link_result_t r)
{
    switch (r) {
    case SIM_LINK_PASSED:
        sim_link_add(&c->cmd_passed, 1);
        break;
    case SIM_LINK_SESSION:
        sim_link_add(&c->cmd_session, 1);
        break;
    case SIM_LINK_BAD_TAG:
        sim_link_add(&c->cmd_bad_tag, 1);
        break;
    case SIM_LINK_REPLAYED:
        sim_link_add(&c->cmd_replayed, 1);
        break;
    case SIM_LINK_MALFORMED:
        sim_link_add(&c->cmd_malformed, 1);
        break;
    case SIM_LINK_BUSY:
        sim_link_add(&c->cmd_busy, 1);
        break;
    case SIM_LINK_STEP_REFUSED:
    default:
        break; /* counted as steps_refused by the node */
    }
}

const char *sim_link_reason(int result)
{
    static const char *const EXEC[10] = {
        "accepted",
        "unknown command kind",
        "unknown mode, or SAFE (only the executive enters it)",
        "a non-finite number",
        "the target quaternion is not unit within 1e-6",
        "Euler angles out of range (roll, yaw in (-180, 180], pitch in [-90, 90] deg)",
        "the target tilts the table beyond its limit",
        "slew rate outside (0, max_slew_rate]",
        "unknown estimator",
        "a mass displacement beyond 1000 mm"};
    static const char *const LINK[6] = {
        "not for the table run the OBC serves (another run's or an earlier boot's, or the OBC idles)",
        "the authentication tag does not verify",
        "replayed or old sequence number",
        "malformed or truncated message",
        "a command already waits for the next control step",
        "the control step was refused (the OBC's clock), the command not applied"};
    const char *s = "unknown result";

    if ((result >= 0) && (result < 10)) {
        s = EXEC[result];
    } else if ((result < 0) && (result >= -6)) {
        s = LINK[-result - 1];
    } else {
        s = "unknown result";
    }
    return s;
}

/* an acknowledgement's encoding into buf (SIM_LINK_MSG_MAX); its length, or -1 */
static int ack_encoding(const adcs_cmd_ack_t *msg, uint8_t *buf)
{
    int len = (msg->text == NULL) ? -1 : adcs_cmd_ack_t_encoded_size(msg);

    return ((len <= 0) || (len > SIM_LINK_MSG_MAX)) ? -1 : adcs_cmd_ack_t_encode(buf, 0, len, msg);
}

int sim_link_sign_ack(adcs_cmd_ack_t *msg, const uint8_t key[SIM_LINK_KEY_BYTES])
{
    uint8_t buf[SIM_LINK_MSG_MAX];

    return seal_into(buf, ack_encoding(msg, buf), key, msg->tag);
}

bool sim_link_ack_verifies(const adcs_cmd_ack_t *msg, const uint8_t key[SIM_LINK_KEY_BYTES])
{
    uint8_t buf[SIM_LINK_MSG_MAX];
    int len = ack_encoding(msg, buf);

    return (len >= 0) && sim_link_opens(buf, (size_t)len, key);
}
