/**
 * @file pil_frame.c
 * @brief The PIL serial protocol's frames: CRC-32, writing, and a byte-at-a-time receiver
 *        (pil_frame.h has the format).
 */
#include "pil_frame.h"

#include <string.h>

uint32_t pil_crc32(uint32_t crc, const uint8_t *data, size_t n)
{
    uint32_t c = ~crc;
    size_t i;
    unsigned b;

    for (i = 0U; i < n; i++) {
        c ^= (uint32_t)data[i];
        for (b = 0U; b < 8U; b++) {
            c = ((c & 1U) != 0U) ? ((c >> 1) ^ 0xEDB88320UL) : (c >> 1);
        }
    }
    return ~c;
}

uint32_t pil_get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

void pil_put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFU);
    p[1] = (uint8_t)((v >> 8) & 0xFFU);
    p[2] = (uint8_t)((v >> 16) & 0xFFU);
    p[3] = (uint8_t)((v >> 24) & 0xFFU);
}

size_t pil_frame_write(uint8_t *out, pil_type_t type, const void *payload, size_t n)
{
    size_t len = 0U;

    if (n <= PIL_PAYLOAD_MAX) {
        out[0] = (uint8_t)PIL_START;
        out[1] = (uint8_t)type;
        out[2] = (uint8_t)(n & 0xFFU);
        out[3] = (uint8_t)((n >> 8) & 0xFFU);
        if (n > 0U) {
            (void)memcpy(&out[PIL_HEADER_BYTES], payload, n);
        }
        pil_put_u32(&out[PIL_HEADER_BYTES + n], pil_crc32(0U, &out[1], 3U + n));
        len = PIL_HEADER_BYTES + n + PIL_CRC_BYTES;
    }
    return len;
}

size_t pil_wire_size(const pil_fields_t *f)
{
    size_t n = 0U;
    uint32_t i;

    for (i = 0U; i < f->n; i++) {
        n += (size_t)(f->field[i].size / f->field[i].elem) * ((f->field[i].real != 0U) ? 8U : 4U);
    }
    return n;
}

/* one integer element of 1, 2 or 4 bytes, zero-extended (the values on the wire are never negative
 * but a 4-byte int32_t's, which goes through whole) */
static uint32_t int_get(const uint8_t *p, uint32_t size)
{
    uint32_t v = 0U;

    if (size == 1U) {
        v = (uint32_t)p[0];
    } else if (size == 2U) {
        uint16_t h;
        (void)memcpy(&h, p, 2U);
        v = (uint32_t)h;
    } else {
        (void)memcpy(&v, p, 4U);
    }
    return v;
}

static void int_put(uint8_t *p, uint32_t size, uint32_t v)
{
    if (size == 1U) {
        p[0] = (uint8_t)(v & 0xFFU);
    } else if (size == 2U) {
        uint16_t h = (uint16_t)(v & 0xFFFFU);
        (void)memcpy(p, &h, 2U);
    } else {
        (void)memcpy(p, &v, 4U);
    }
}

size_t pil_encode(uint8_t *out, const void *obj, const pil_fields_t *f)
{
    const uint8_t *o = (const uint8_t *)obj;
    size_t at = 0U;
    uint32_t i;
    uint32_t k;

    for (i = 0U; i < f->n; i++) {
        const pil_field_t *d = &f->field[i];
        for (k = 0U; k < d->size; k += d->elem) {
            if (d->real != 0U) {
                (void)memcpy(&out[at], &o[d->offset + k], 8U);
                at += 8U;
            } else {
                pil_put_u32(&out[at], int_get(&o[d->offset + k], d->elem));
                at += 4U;
            }
        }
    }
    return at;
}

void pil_decode(void *obj, const uint8_t *in, const pil_fields_t *f)
{
    uint8_t *o = (uint8_t *)obj;
    size_t at = 0U;
    uint32_t i;
    uint32_t k;

    (void)memset(obj, 0, f->struct_size);
    for (i = 0U; i < f->n; i++) {
        const pil_field_t *d = &f->field[i];
        for (k = 0U; k < d->size; k += d->elem) {
            if (d->real != 0U) {
                (void)memcpy(&o[d->offset + k], &in[at], 8U);
                at += 8U;
            } else {
                int_put(&o[d->offset + k], d->elem, pil_get_u32(&in[at]));
                at += 4U;
            }
        }
    }
}

uint32_t pil_fields_fingerprint(void)
{
    const pil_fields_t *const all[3] = {&PIL_FIELDS_CONFIG, &PIL_FIELDS_INPUT, &PIL_FIELDS_OUTPUT};
    uint32_t crc = 0U;
    uint32_t t;
    uint32_t i;

    for (t = 0U; t < 3U; t++) {
        for (i = 0U; i < all[t]->n; i++) {
            uint8_t w[8];
            pil_put_u32(&w[0], all[t]->field[i].size / all[t]->field[i].elem);
            pil_put_u32(&w[4], all[t]->field[i].real);
            crc = pil_crc32(crc, w, sizeof(w));
        }
    }
    return crc;
}

void pil_rx_init(pil_rx_t *rx)
{
    rx->have = 0U;
    rx->dropped = 0U;
}

static size_t rx_payload_len(const pil_rx_t *rx)
{
    return (size_t)rx->buf[2] | ((size_t)rx->buf[3] << 8);
}

int pil_rx_byte(pil_rx_t *rx, uint8_t byte)
{
    int done = 0;

    if (rx->have == 0U) {
        if (byte == (uint8_t)PIL_START) { /* anything else between frames is skipped */
            rx->buf[0] = byte;
            rx->have = 1U;
        }
    } else {
        rx->buf[rx->have] = byte;
        rx->have++;
        if ((rx->have == PIL_HEADER_BYTES) && (rx_payload_len(rx) > PIL_PAYLOAD_MAX)) {
            rx->dropped++; /* a length no frame has: drop it and look for the next start */
            rx->have = 0U;
        } else if (rx->have >= PIL_HEADER_BYTES) {
            size_t n = rx_payload_len(rx);
            if (rx->have == (PIL_HEADER_BYTES + n + PIL_CRC_BYTES)) {
                if (pil_crc32(0U, &rx->buf[1], 3U + n) == pil_get_u32(&rx->buf[PIL_HEADER_BYTES + n])) {
                    done = 1;
                } else {
                    rx->dropped++;
                }
                rx->have = 0U;
            }
        } else {
            /* still in the header */
        }
    }
    return done;
}

pil_type_t pil_rx_type(const pil_rx_t *rx)
{
    return (pil_type_t)rx->buf[1];
}

size_t pil_rx_len(const pil_rx_t *rx)
{
    return rx_payload_len(rx);
}

const uint8_t *pil_rx_payload(const pil_rx_t *rx)
{
    return &rx->buf[PIL_HEADER_BYTES];
}
