/* Only the recorded deviations' shapes: D-01, a block-scope struct object initialised
 * from one call; D-02, an API function used in its own unit only; D-03 (fix.h), a union of
 * API struct states. */
#include "fix.h"

fix_vec3_t fix_vec3(double x, double y, double z)
{
    fix_vec3_t r;
    r.v[0] = x;
    r.v[1] = y;
    r.v[2] = z;
    return r;
}

double fix_api_sum(fix_vec3_t a)
{
    fix_vec3_t b = fix_vec3(a.v[0], a.v[1], a.v[2]);
    return b.v[0] + b.v[1] + b.v[2];
}

double fix_api_twice(void);

double fix_api_twice(void)
{
    return fix_api_sum(fix_vec3(1.0, 2.0, 3.0));
}

double fix_api_either(const fix_either_t *e)
{
    return (e->which == 0) ? e->state.vec.v[0] : e->state.mat.m[0][0];
}
