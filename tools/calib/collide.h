/* tools/calib/collide.h - convex shapes of the calibration cell (capsules for the
 * robot's links and sight lines, oriented boxes for the cage and the
 * gripper) and their intersection test by libccd's MPR, which needs only a
 * support function per shape and allocates nothing. */
#ifndef ZK_TOOLS_COLLIDE_H
#define ZK_TOOLS_COLLIDE_H

typedef enum zk_shape_kind { ZK_SHAPE_CAPSULE = 0, ZK_SHAPE_BOX = 1 } zk_shape_kind;

typedef struct zk_shape_t {
    zk_shape_kind kind;
    double a[3], b[3], r;   /* capsule: segment a-b, radius r (0: a segment) */
    double c[3], R[3][3], h[3]; /* box: centre, axes (columns of R), half sizes */
} zk_shape_t;

void zk_shape_capsule(zk_shape_t *s, const double a[3], const double b[3], double r);
/* An axis-aligned box from its corners. */
void zk_shape_box_aabb(zk_shape_t *s, const double lo[3], const double hi[3]);

/* 1 when the two shapes intersect (touching counts), else 0. */
int zk_collide(const zk_shape_t *x, const zk_shape_t *y);

#endif
