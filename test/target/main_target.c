/**
 * @file main_target.c
 * @brief The bare-metal test image: runs the self-checks, prints through
 *        semihosting, exits with their status.
 */
#include "selfcheck.h"
#include "semihost.h"

#include "adcs/adcs.h"

void target_exit(int status);

/* The executive's whole state, caller-owned, within its 4 KiB budget on the OBC (the build fails when it
 * grows past it; the host's is a few bytes larger: its enums are four bytes, the Arm EABI's one). The
 * budgets of code size, stack and instructions per step are not met yet: make size and make bench. */
typedef char adcs_state_within_its_4_KiB_budget[(sizeof(adcs_t) <= 4096U) ? 1 : -1];

static void emit_line(const char *line)
{
    semihost_write(line);
    semihost_write("\n");
}

void target_exit(int status)
{
    semihost_exit(status);
}

int main(void)
{
    return (selfcheck_run(emit_line) == 0) ? 0 : 1;
}
