/* Real violations the filter must refuse: rule 9.3 (an array partly initialised), rule 8.7
 * (an external function, not in the API, used in its own unit only), rule 19.2 (below). */
#include "fix.h"

double fix_helper(double x);

double fix_helper(double x)
{
    return 2.0 * x;
}

double fix_api_sum(fix_vec3_t a)
{
    double part[3] = {1.0, 2.0};
    return fix_helper(a.v[0]) + part[2];
}

/* a union outside the API's headers, of plain types: type punning */
double fix_pun(double x);

double fix_pun(double x)
{
    union {
        double d;
        unsigned long u;
    } pun;
    pun.d = x;
    return ((pun.u & 1UL) > 0UL) ? 1.0 : 0.0;
}
