/**
 * @file pil_frame.h
 * @brief The serial protocol between the OBC image and the table that drives it over a UART
 *        (processor in the loop: `adcs-pil`, doc/pil.md). Shared by the image's HAL
 *        (hal_mps2_uart.c) and the host; libc only, no allocation. Nothing here is part of libadcs.
 *
 * A frame on the wire, every multi-byte field little-endian:
 *
 *     0xA5 | type (1 byte) | length N (2 bytes) | payload (N bytes) | CRC-32 (4 bytes)
 *
 * The CRC is CRC-32/ISO-HDLC (the one of zlib and Ethernet: polynomial 0x04C11DB7 reflected,
 * initial value and final XOR 0xFFFFFFFF) over type, length and payload. A frame whose length is
 * beyond PIL_PAYLOAD_MAX or whose CRC fails is dropped whole and counted; the receiver then looks
 * for the next start byte. Nothing of a dropped frame is used.
 *
 * The payloads of CONFIG, SENSORS and TELEMETRY are adcs_config_t, adcs_input_t and adcs_output_t
 * field by field, in declaration order: every double as 8 bytes (IEEE-754, little-endian), every
 * integer, bool and enum as 4 bytes (unsigned, little-endian). The field tables come from the public
 * headers at build time (tools/pil_fields.py, which writes build/pil_fields.c): each side's compiler
 * places the fields in its own layout (the Arm EABI's enums are as small as their values allow,
 * x86-64's are 4 bytes), so neither side depends on the other's. The image's HELLO carries the three
 * payloads' lengths and a fingerprint of the tables, which the host compares with its own before it
 * sends anything: an image built from other headers is refused.
 */
#ifndef PIL_FRAME_H
#define PIL_FRAME_H

#include <stddef.h>
#include <stdint.h>

#include "adcs/adcs.h"

#define PIL_START 0xA5U            /**< a frame's first byte */
#define PIL_HEADER_BYTES 4U        /**< start, type, length */
#define PIL_CRC_BYTES 4U           /**< the CRC-32 after the payload */
#define PIL_PAYLOAD_MAX 8192U      /**< [B] the longest payload either side accepts */
#define PIL_PROTOCOL_VERSION 1U    /**< HELLO's first word */

/** What a frame carries. Host to image: HELLO (empty: who is there?), CONFIG, SENSORS, STOP; image to host:
 *  HELLO, READY, WHEELS, TELEMETRY. A run: the image says HELLO at boot and again to each empty HELLO until
 *  it is configured; the host sends CONFIG; the image answers READY; then each control step SENSORS from the
 *  host, WHEELS (always) and TELEMETRY (when adcs_step returned ADCS_OK) from the image, then its READY;
 *  STOP at the end. */
typedef enum {
    PIL_HELLO = 1,     /**< image: u32 version, the wire lengths of CONFIG, SENSORS and TELEMETRY, u32 the tables'
                            fingerprint (pil_fields_fingerprint) */
    PIL_CONFIG = 2,    /**< host: the adcs_config_t to fly */
    PIL_READY = 3,     /**< image: waiting for the next SENSORS (after CONFIG: flying; after a step: the step's
                            answer is complete); no payload */
    PIL_SENSORS = 4,   /**< host: one control step's adcs_input_t (its command included) */
    PIL_WHEELS = 5,    /**< image: 4 doubles, the wheel torques [N m]; u32 the step's SysTick ticks; u32 the ticks of
                            the calibration loop (PIL_CAL_INSTRUCTIONS instructions); u32 frames dropped so far */
    PIL_TELEMETRY = 6, /**< image: the step's adcs_output_t (only when adcs_step returned ADCS_OK) */
    PIL_STOP = 7       /**< host: the run is over; the image exits through semihosting with status 0 */
} pil_type_t;

/** The calibration loop's instructions: the image times it once at start-up, so that SysTick ticks convert
 *  into instructions without knowing the emulator's clock (QEMU -icount: each instruction takes the same time). */
#define PIL_CAL_INSTRUCTIONS 200000U

/** [B] a WHEELS payload */
#define PIL_WHEELS_BYTES ((ADCS_WHEELS_MAX * 8U) + 12U)
/** [B] a HELLO payload */
#define PIL_HELLO_BYTES 20U

#if defined(__BYTE_ORDER__) && (__BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__)
#error "pil_frame.c copies doubles as little-endian bytes; this side is not little-endian"
#endif

/** One field of a structure on the wire. */
typedef struct {
    uint32_t offset; /**< [B] offsetof in this side's layout */
    uint32_t size;   /**< [B] its whole size (an array's: all its elements) */
    uint32_t elem;   /**< [B] one element: 8 for a double, else the integer's, bool's or enum's size */
    uint32_t real;   /**< 1: doubles, 0: integers */
} pil_field_t;

/** A structure's fields (build/pil_fields.c, generated). */
typedef struct {
    const pil_field_t *field; /**< in declaration order */
    uint32_t n;               /**< how many */
    uint32_t struct_size;     /**< [B] sizeof the structure on this side */
} pil_fields_t;

extern const pil_fields_t PIL_FIELDS_CONFIG; /**< adcs_config_t */
extern const pil_fields_t PIL_FIELDS_INPUT;  /**< adcs_input_t */
extern const pil_fields_t PIL_FIELDS_OUTPUT; /**< adcs_output_t */

/** [B] the wire length of a structure: 8 per double, 4 per integer element. */
size_t pil_wire_size(const pil_fields_t *f);

/** Write obj's fields to out (pil_wire_size(f) bytes). @return the bytes written */
size_t pil_encode(uint8_t *out, const void *obj, const pil_fields_t *f);

/** Read obj's fields from in (pil_wire_size(f) bytes); obj is zeroed first (its padding included). */
void pil_decode(void *obj, const uint8_t *in, const pil_fields_t *f);

/** A fingerprint of the three tables: each field's element count and kind, in order (not its size,
 *  which is the side's own). Equal on both sides iff they were built from the same headers. */
uint32_t pil_fields_fingerprint(void);

/**
 * @brief CRC-32/ISO-HDLC of n bytes, continuing from crc (0 to start).
 * Check value: "123456789" gives 0xCBF43926.
 */
uint32_t pil_crc32(uint32_t crc, const uint8_t *data, size_t n);

/**
 * @brief Write a frame into out.
 * @param[out] out     at least PIL_HEADER_BYTES + n + PIL_CRC_BYTES bytes
 * @param[in]  type    what it carries
 * @param[in]  payload n bytes (NULL when n is 0)
 * @return the frame's length in bytes, or 0 when n > PIL_PAYLOAD_MAX
 */
size_t pil_frame_write(uint8_t *out, pil_type_t type, const void *payload, size_t n);

/** A receiver: feed it bytes one at a time; it says when a whole, checked frame has come. */
typedef struct {
    uint8_t buf[PIL_HEADER_BYTES + PIL_PAYLOAD_MAX + PIL_CRC_BYTES]; /**< the frame being received */
    size_t have;                                                    /**< its bytes so far */
    uint32_t dropped;                                               /**< frames dropped: bad length or CRC */
} pil_rx_t;

/** Start a receiver: nothing received, nothing dropped. */
void pil_rx_init(pil_rx_t *rx);

/**
 * @brief Take one byte.
 * @return 1 when it completed a frame whose CRC checks (then pil_rx_type/pil_rx_payload/pil_rx_len
 *         describe it until the next call), 0 otherwise (a byte outside a frame is skipped; a frame
 *         that fails is dropped and counted)
 */
int pil_rx_byte(pil_rx_t *rx, uint8_t byte);

/** The received frame's type (after pil_rx_byte returned 1). */
pil_type_t pil_rx_type(const pil_rx_t *rx);

/** The received frame's payload length [B]. */
size_t pil_rx_len(const pil_rx_t *rx);

/** The received frame's payload. */
const uint8_t *pil_rx_payload(const pil_rx_t *rx);

/** Little-endian u32 at p. */
uint32_t pil_get_u32(const uint8_t *p);

/** Write v little-endian at p. */
void pil_put_u32(uint8_t *p, uint32_t v);

#endif /* PIL_FRAME_H */
