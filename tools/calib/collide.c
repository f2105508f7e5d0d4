/* tools/calib/collide.c - support functions of capsules and boxes for libccd's
 * MPR intersection test (see collide.h). */
#include "calib/collide.h"
#include "zednik/geometry.h"

#include <ccd/ccd.h>
#include <math.h>
#include <string.h>

void zk_shape_capsule(zk_shape_t *s, const double a[3], const double b[3], double r)
{
    memset(s, 0, sizeof *s);
    s->kind = ZK_SHAPE_CAPSULE;
    memcpy(s->a, a, sizeof s->a);
    memcpy(s->b, b, sizeof s->b);
    s->r = r;
}

void zk_shape_box_aabb(zk_shape_t *s, const double lo[3], const double hi[3])
{
    memset(s, 0, sizeof *s);
    s->kind = ZK_SHAPE_BOX;
    for (int i = 0; i < 3; i++) {
        s->c[i] = 0.5 * (lo[i] + hi[i]);
        s->h[i] = 0.5 * (hi[i] - lo[i]);
        s->R[i][i] = 1;
    }
}

/* The point of the shape farthest along dir. */
static void zk__support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const zk_shape_t *s = obj;
    const double *d = dir->v;
    if (s->kind == ZK_SHAPE_CAPSULE) {
        double da = zk_vec3_dot(d, s->a), db = zk_vec3_dot(d, s->b);
        const double *e = da >= db ? s->a : s->b;
        double n = zk_vec3_norm(d);
        double k = n > 0 ? s->r / n : 0;
        for (int i = 0; i < 3; i++) out->v[i] = e[i] + k * d[i];
        return;
    }
    double proj[3]; /* dir in the box's axes */
    zk_rot_tapply(s->R, d, proj);
    for (int i = 0; i < 3; i++) out->v[i] = s->c[i];
    for (int j = 0; j < 3; j++) {
        double sg = proj[j] >= 0 ? s->h[j] : -s->h[j];
        for (int i = 0; i < 3; i++) out->v[i] += sg * s->R[i][j];
    }
}

static void zk__center(const void *obj, ccd_vec3_t *out)
{
    const zk_shape_t *s = obj;
    for (int i = 0; i < 3; i++)
        out->v[i] = s->kind == ZK_SHAPE_CAPSULE ? 0.5 * (s->a[i] + s->b[i]) : s->c[i];
}

int zk_collide(const zk_shape_t *x, const zk_shape_t *y)
{
    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = zk__support;
    ccd.support2 = zk__support;
    ccd.center1 = zk__center;
    ccd.center2 = zk__center;
    ccd.max_iterations = 500; /* bounded: MPR converges in a handful */
    ccd.mpr_tolerance = 1e-9;
    return ccdMPRIntersect(x, y, &ccd) ? 1 : 0;
}
