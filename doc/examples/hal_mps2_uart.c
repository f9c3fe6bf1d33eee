/**
 * @file hal_mps2_uart.c
 * @brief The HAL of hal.h for the emulated board (QEMU's mps2-an500, a Cortex-M7): every control
 *        tick comes as a sensor frame on the CMSDK UART0 from the table that drives the image
 *        (`adcs-pil`), and the wheel and telemetry frames go back on it (pil_frame.h has the
 *        protocol, doc/pil.md the whole loop). SysTick times each adcs_step().
 *
 * A real board's HAL has the same shape over its own UART driver (or a USB serial adapter's):
 * read frames into a pil_rx_t byte by byte, answer with pil_frame_write().
 *
 * Timing: SysTick counts down at the processor clock; under QEMU's -icount every instruction takes
 * the same virtual time, so a loop of PIL_CAL_INSTRUCTIONS known instructions, timed once at start,
 * turns ticks into instructions (the host does the division: WHEELS carries both counts).
 */
#include <stdint.h>
#include <string.h>

#include "hal.h"
#include "pil_frame.h"
#include "semihost.h"

/* CMSDK APB UART0 of the MPS2 FPGA images (Arm DDI 0479, "APB UART"; QEMU's cmsdk-apb-uart) */
#define UART0_BASE 0x40004000UL
#define UART_DATA (*(volatile uint32_t *)(UART0_BASE + 0x00UL))
#define UART_STATE (*(volatile uint32_t *)(UART0_BASE + 0x04UL)) /* bit 0 TX full, bit 1 RX full */
#define UART_CTRL (*(volatile uint32_t *)(UART0_BASE + 0x08UL))  /* bit 0 TX enable, bit 1 RX enable */
#define UART_BAUDDIV (*(volatile uint32_t *)(UART0_BASE + 0x10UL))
/* SysTick (Armv7-M ARM, B3.3) */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010UL) /* bit 0 enable, bit 2 processor clock */
#define SYST_RVR (*(volatile uint32_t *)0xE000E014UL)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018UL)
#define SYST_MASK 0x00FFFFFFUL

void target_exit(int status);

static pil_rx_t g_rx;                    /* the receiver, with its count of dropped frames */
static adcs_input_t g_in;                /* the last sensor frame */
static uint8_t g_tx[PIL_HEADER_BYTES + PIL_PAYLOAD_MAX + PIL_CRC_BYTES];
static uint8_t g_payload[PIL_PAYLOAD_MAX]; /* a structure's wire form */
static uint32_t g_step_start;            /* SysTick when adcs_step() began */
static uint32_t g_cal_ticks;             /* SysTick ticks of the calibration loop */

void target_exit(int status)
{
    semihost_exit(status);
}

static void uart_put(uint8_t b)
{
    while ((UART_STATE & 1UL) != 0UL) {
    }
    UART_DATA = (uint32_t)b;
}

static uint8_t uart_get(void)
{
    while ((UART_STATE & 2UL) == 0UL) {
    }
    return (uint8_t)(UART_DATA & 0xFFUL);
}

static void send(pil_type_t type, const void *payload, size_t n)
{
    size_t len = pil_frame_write(g_tx, type, payload, n);
    size_t i;

    for (i = 0U; i < len; i++) {
        uart_put(g_tx[i]);
    }
}

/* the next good frame of an expected length (a STOP ends the image; a HELLO, the host asking who is
 * there, is answered with hello when that is given; anything else is counted and skipped) */
static void receive(pil_type_t want, size_t len, const uint8_t *hello)
{
    for (;;) {
        if (pil_rx_byte(&g_rx, uart_get()) != 0) {
            pil_type_t t = pil_rx_type(&g_rx);
            if (t == PIL_STOP) {
                semihost_exit(0);
            }
            if ((t == want) && (pil_rx_len(&g_rx) == len)) {
                return;
            }
            if ((t == PIL_HELLO) && (hello != NULL)) {
                send(PIL_HELLO, hello, PIL_HELLO_BYTES);
            } else {
                g_rx.dropped++; /* well formed, but not what comes now */
            }
        }
    }
}

static uint32_t ticks_since(uint32_t start)
{
    return (start - SYST_CVR) & SYST_MASK; /* SysTick counts down, 24 bits */
}

static void calibrate(void)
{
    uint32_t n = PIL_CAL_INSTRUCTIONS / 2U; /* the loop body: subs, bne */
    uint32_t t0 = SYST_CVR;

    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
    g_cal_ticks = ticks_since(t0);
}

bool hal_read_config(adcs_config_t *cfg)
{
    uint8_t hello[PIL_HELLO_BYTES];

    UART_BAUDDIV = 16UL;
    UART_CTRL = 3UL;
    SYST_RVR = SYST_MASK;
    SYST_CVR = 0UL;
    SYST_CSR = 5UL;
    pil_rx_init(&g_rx);
    calibrate();
    pil_put_u32(&hello[0], PIL_PROTOCOL_VERSION);
    pil_put_u32(&hello[4], (uint32_t)pil_wire_size(&PIL_FIELDS_CONFIG));
    pil_put_u32(&hello[8], (uint32_t)pil_wire_size(&PIL_FIELDS_INPUT));
    pil_put_u32(&hello[12], (uint32_t)pil_wire_size(&PIL_FIELDS_OUTPUT));
    pil_put_u32(&hello[16], pil_fields_fingerprint());
    send(PIL_HELLO, hello, sizeof(hello)); /* at boot; again whenever the host asks, until it configures */
    receive(PIL_CONFIG, pil_wire_size(&PIL_FIELDS_CONFIG), hello);
    pil_decode(cfg, pil_rx_payload(&g_rx), &PIL_FIELDS_CONFIG);
    return true;
}

double hal_wait_for_tick(void)
{
    send(PIL_READY, NULL, 0U); /* the last step's answer is complete */
    receive(PIL_SENSORS, pil_wire_size(&PIL_FIELDS_INPUT), NULL);
    pil_decode(&g_in, pil_rx_payload(&g_rx), &PIL_FIELDS_INPUT);
    return g_in.t_s;
}

void hal_read_sensors(adcs_input_t *in)
{
    *in = g_in;
}

bool hal_poll_command(adcs_command_t *cmd)
{
    *cmd = g_in.command;
    g_step_start = SYST_CVR; /* adcs_step() comes next */
    return g_in.has_command;
}

void hal_write_wheels(const double *torque_Nm)
{
    uint8_t p[PIL_WHEELS_BYTES];
    uint32_t ticks = ticks_since(g_step_start);

    (void)memcpy(p, torque_Nm, ADCS_WHEELS_MAX * sizeof(double));
    pil_put_u32(&p[ADCS_WHEELS_MAX * 8U], ticks);
    pil_put_u32(&p[(ADCS_WHEELS_MAX * 8U) + 4U], g_cal_ticks);
    pil_put_u32(&p[(ADCS_WHEELS_MAX * 8U) + 8U], g_rx.dropped);
    send(PIL_WHEELS, p, sizeof(p));
}

void hal_publish_telemetry(const adcs_output_t *out)
{
    send(PIL_TELEMETRY, g_payload, pil_encode(g_payload, out, &PIL_FIELDS_OUTPUT));
}
