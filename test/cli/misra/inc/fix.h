/* The fixture's public header: what the filter takes for the API. */
#ifndef FIX_H
#define FIX_H
typedef struct {
    double v[3];
} fix_vec3_t;
typedef struct {
    double m[3][3];
} fix_mat3_t;
/* D-03's shape: one union of two API struct states, one in use at a time */
typedef struct {
    int which;
    union {
        fix_vec3_t vec;
        fix_mat3_t mat;
    } state;
} fix_either_t;
fix_vec3_t fix_vec3(double x, double y, double z);
double fix_api_sum(fix_vec3_t a);
double fix_api_either(const fix_either_t *e);
#endif
