/**
 * @file ground_serve.h
 * @brief adcs-ground serve: the ground station in a browser. A small HTTP server (libmicrohttpd) on
 *        the LCM bus as the ground node: one page (sim/lab/ground_page.html) with live plots of the
 *        telemetry and the table's truth, streamed as Server-Sent Events, and a command form whose
 *        commands the server signs with the lab's key as adcs-ground signs them. Host only.
 *
 * Endpoints (each needs ?token=T when the server was started with a token):
 *   GET  /            the page
 *   GET  /chart.js    Chart.js, from Debian's libjs-chart.js (served from the installed file)
 *   GET  /events      text/event-stream: the last minute of samples, then each new one, one JSON object per
 *                     event (its fields: sim/lab/README.md, "The browser ground station")
 *   POST /command?kind=K&...   a ground command (kind mode|target|slew|estimator|balance and its values);
 *                     the answer is JSON {"result": "accepted"|"rejected"|"no-ack"|"refused", "text": ...}
 *                     once the OBC's acknowledgement (verified with the key) has come or the timeout passed
 *   GET  /status      JSON: the server's counters (samples, clients, commands, requests refused)
 */
#ifndef GROUND_SERVE_H
#define GROUND_SERVE_H

#include <lcm/lcm.h>
#include <stdint.h>

#include "sim_link.h"
#include "sim_node.h"

/** What the server was started with. */
typedef struct {
    const char *listen;     /**< "ADDR:PORT" (an IPv4 address) */
    const char *token;      /**< the access token every request must carry, or NULL: none needed */
    const uint8_t *key;     /**< the lab's key: commands are signed, telemetry and truth verified with it */
    double ack_timeout_s;   /**< [s] the longest wait for a command's acknowledgement */
    double run_s;           /**< [s] serve this long, then stop (0: until SIGINT or SIGTERM) */
} ground_serve_opts_t;

/**
 * @brief Serve until a signal (or run_s): the LCM loop in this thread, the HTTP server in its own.
 * @param[in] lcm the bus
 * @param[in] ch  the channels (a prefix's)
 * @return 0 stopped; 1 the address cannot be listened on, or LCM failed (the reason printed)
 */
int ground_serve(lcm_t *lcm, const sim_channels_t *ch, const ground_serve_opts_t *o);

#endif /* GROUND_SERVE_H */
