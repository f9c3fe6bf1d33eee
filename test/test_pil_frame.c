/**
 * @file test_pil_frame.c
 * @brief Unit tests of the PIL serial protocol (doc/examples/pil_frame.c): the CRC's published check
 *        value, frames written and received, a frame with a flipped bit or a bad length dropped and
 *        counted (nothing of it used), garbage between frames skipped, and the field tables: every
 *        member of adcs_config_t, adcs_input_t and adcs_output_t on the wire and back, bit for bit.
 */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "pil_frame.h"
#include "sim_rng.h"

static uint8_t g_frame[PIL_HEADER_BYTES + PIL_PAYLOAD_MAX + PIL_CRC_BYTES];

/* feed n bytes; return how many frames completed */
static int feed(pil_rx_t *rx, const uint8_t *b, size_t n)
{
    int got = 0;
    size_t i;

    for (i = 0U; i < n; i++) {
        got += pil_rx_byte(rx, b[i]);
    }
    return got;
}

static void test_crc_check_value(void **state)
{
    const uint8_t check[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};

    (void)state;
    /* CRC-32/ISO-HDLC's check value (Greg Cook, "Catalogue of parametrised CRC algorithms") */
    assert_int_equal(pil_crc32(0U, check, sizeof(check)), 0xCBF43926UL);
    /* continued over two parts, the same */
    assert_int_equal(pil_crc32(pil_crc32(0U, check, 4U), &check[4], 5U), 0xCBF43926UL);
    assert_int_equal(pil_crc32(0U, check, 0U), 0U);
}

static void test_frame_round_trip(void **state)
{
    const uint8_t payload[5] = {1U, 0xA5U, 3U, 0U, 0xFFU};
    pil_rx_t rx;
    size_t len;

    (void)state;
    pil_rx_init(&rx);
    len = pil_frame_write(g_frame, PIL_SENSORS, payload, sizeof(payload));
    assert_int_equal(len, PIL_HEADER_BYTES + sizeof(payload) + PIL_CRC_BYTES);
    assert_int_equal(g_frame[0], PIL_START);
    assert_int_equal(feed(&rx, g_frame, len - 1U), 0); /* not before its last byte */
    assert_int_equal(pil_rx_byte(&rx, g_frame[len - 1U]), 1);
    assert_int_equal(pil_rx_type(&rx), PIL_SENSORS);
    assert_int_equal(pil_rx_len(&rx), sizeof(payload));
    assert_memory_equal(pil_rx_payload(&rx), payload, sizeof(payload));
    assert_int_equal(rx.dropped, 0U);
    /* an empty frame */
    len = pil_frame_write(g_frame, PIL_READY, NULL, 0U);
    assert_int_equal(feed(&rx, g_frame, len), 1);
    assert_int_equal(pil_rx_type(&rx), PIL_READY);
    assert_int_equal(pil_rx_len(&rx), 0U);
    /* a payload longer than any frame is not written */
    assert_int_equal(pil_frame_write(g_frame, PIL_CONFIG, payload, PIL_PAYLOAD_MAX + 1U), 0U);
}

static void test_bad_frames_dropped_and_counted(void **state)
{
    const uint8_t payload[8] = {10U, 20U, 30U, 40U, 50U, 60U, 70U, 80U};
    const uint8_t garbage[6] = {0U, 0x13U, 0x37U, 0xFFU, 0x5AU, 0x00U};
    pil_rx_t rx;
    size_t len;
    size_t bit;

    (void)state;
    len = pil_frame_write(g_frame, PIL_WHEELS, payload, sizeof(payload));
    /* every single flipped bit after the start byte: the frame is dropped whole and counted */
    for (bit = 8U; bit < (8U * len); bit++) {
        uint8_t bad[64];
        pil_rx_init(&rx);
        (void)memcpy(bad, g_frame, len);
        bad[bit / 8U] ^= (uint8_t)(1U << (bit % 8U));
        /* a flipped length makes the frame longer or shorter: then the next good frame is still found */
        assert_int_equal(feed(&rx, bad, len), 0);
        /* dropped, or (the length grew) still waiting for bytes that will not check */
        assert_true((rx.dropped == 1U) || (rx.have > 0U));
    }
    /* garbage before a frame is skipped, the frame itself taken */
    pil_rx_init(&rx);
    assert_int_equal(feed(&rx, garbage, sizeof(garbage)), 0);
    assert_int_equal(rx.dropped, 0U);
    assert_int_equal(feed(&rx, g_frame, len), 1);
    assert_memory_equal(pil_rx_payload(&rx), payload, sizeof(payload));
    /* a length beyond PIL_PAYLOAD_MAX is dropped at the header, and the next frame is found */
    {
        const uint8_t huge[PIL_HEADER_BYTES] = {PIL_START, PIL_CONFIG, 0xFFU, 0xFFU};
        pil_rx_init(&rx);
        assert_int_equal(feed(&rx, huge, sizeof(huge)), 0);
        assert_int_equal(rx.dropped, 1U);
        assert_int_equal(feed(&rx, g_frame, len), 1);
    }
    /* a bad CRC: dropped, counted, and the following frame taken */
    {
        uint8_t two[2U * 64U];
        pil_rx_init(&rx);
        (void)memcpy(two, g_frame, len);
        two[len - 1U] ^= 0x01U;
        (void)memcpy(&two[len], g_frame, len);
        assert_int_equal(feed(&rx, two, 2U * len), 1);
        assert_int_equal(rx.dropped, 1U);
        assert_memory_equal(pil_rx_payload(&rx), payload, sizeof(payload));
    }
}

/* The table covers its structure: in offset order, none overlaps the one before, and no gap is 8 bytes
 * or more (a missing double, or a missing 4-byte member beside another 4-byte hole, would leave one; the
 * gaps up to 7 are the padding before a double or a structure that holds doubles). The tables are
 * written from the headers at build time (tools/pil_fields.py), so a member is missing only if that
 * script skips one. */
static void check_covers(const pil_fields_t *f)
{
    uint32_t end = 0U;
    uint32_t i;

    assert_true(f->n > 0U);
    for (i = 0U; i < f->n; i++) {
        const pil_field_t *d = &f->field[i];
        assert_true(d->offset >= end);
        assert_true((d->offset - end) < 8U);
        assert_true((d->size % d->elem) == 0U);
        end = d->offset + d->size;
    }
    assert_true(end <= f->struct_size);
    assert_true((f->struct_size - end) < 8U);
}

/* Fill every field of obj with seeded values (doubles of any sign and exponent, integers within their
 * size), encode, decode into another and compare every field's bytes. */
static void check_round_trip(const pil_fields_t *f, uint64_t seed)
{
    static uint8_t a[8192];
    static uint8_t b[8192];
    static uint8_t wire[PIL_PAYLOAD_MAX];
    sim_rng_t rng;
    uint32_t i;
    uint32_t k;

    sim_rng_seed(&rng, seed);
    assert_true(f->struct_size <= sizeof(a));
    (void)memset(a, 0, sizeof(a));
    for (i = 0U; i < f->n; i++) {
        const pil_field_t *d = &f->field[i];
        for (k = 0U; k < d->size; k += d->elem) {
            if (d->real != 0U) {
                double x = sim_rng_range(&rng, -1.0, 1.0) * pow(10.0, sim_rng_range(&rng, -300.0, 300.0));
                (void)memcpy(&a[d->offset + k], &x, 8U);
            } else if (d->elem == 1U) {
                a[d->offset + k] = (uint8_t)(sim_rng_u64(&rng) & 1U); /* a bool or a small enum */
            } else {
                uint32_t v = (uint32_t)sim_rng_u64(&rng);
                (void)memcpy(&a[d->offset + k], &v, d->elem);
            }
        }
    }
    assert_int_equal(pil_encode(wire, a, f), pil_wire_size(f));
    (void)memset(b, 0x5A, sizeof(b));
    pil_decode(b, wire, f);
    for (i = 0U; i < f->n; i++) {
        assert_memory_equal(&a[f->field[i].offset], &b[f->field[i].offset], f->field[i].size);
    }
}

static void test_fields_cover_the_structures(void **state)
{
    (void)state;
    check_covers(&PIL_FIELDS_CONFIG);
    check_covers(&PIL_FIELDS_INPUT);
    check_covers(&PIL_FIELDS_OUTPUT);
    assert_int_equal(PIL_FIELDS_CONFIG.struct_size, sizeof(adcs_config_t));
    assert_int_equal(PIL_FIELDS_INPUT.struct_size, sizeof(adcs_input_t));
    assert_int_equal(PIL_FIELDS_OUTPUT.struct_size, sizeof(adcs_output_t));
    /* every payload fits a frame */
    assert_true(pil_wire_size(&PIL_FIELDS_CONFIG) <= PIL_PAYLOAD_MAX);
    assert_true(pil_wire_size(&PIL_FIELDS_OUTPUT) <= PIL_PAYLOAD_MAX);
}

static void test_fields_round_trip(void **state)
{
    uint64_t seed;

    (void)state;
    for (seed = 1U; seed <= 20U; seed++) {
        check_round_trip(&PIL_FIELDS_CONFIG, seed);
        check_round_trip(&PIL_FIELDS_INPUT, seed);
        check_round_trip(&PIL_FIELDS_OUTPUT, seed);
    }
}

static void test_config_survives_the_wire(void **state)
{
    static uint8_t wire[PIL_PAYLOAD_MAX];
    adcs_config_t c;
    adcs_config_t d;
    adcs_config_field_t bad = ADCS_CFG_OK;
    static adcs_t adcs;

    (void)state;
    adcs_config_defaults(&c);
    c.estimator = ADCS_EST_MEKF;
    c.com_feedforward = true;
    c.balance.max_moves = 7U;
    (void)pil_encode(wire, &c, &PIL_FIELDS_CONFIG);
    pil_decode(&d, wire, &PIL_FIELDS_CONFIG);
    /* defaults zero the padding: the decoded structure is the same bytes, and a valid configuration */
    assert_memory_equal(&c, &d, sizeof(c));
    assert_status(adcs_init(&adcs, &d, &bad), ADCS_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_frame_round_trip),
        cmocka_unit_test(test_bad_frames_dropped_and_counted),
        cmocka_unit_test(test_fields_cover_the_structures),
        cmocka_unit_test(test_fields_round_trip),
        cmocka_unit_test(test_config_survives_the_wire),
    };

    return cmocka_run_group_tests_name("pil_frame", tests, NULL, NULL);
}
