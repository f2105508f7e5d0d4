/* zednik/clearance.h - the arm against the cell (SPEC 10): the arm's four
 * capsules, oriented-box obstacles, the exact segment-to-solid-box
 * distance, and the clearance of a configuration.
 *
 * Allocation-free like the rest of the core. A request's obstacles are
 * prepared once (zk_box_prepare: rotation matrix, bounding sphere); every
 * clearance query then culls by bounding spheres before the exact
 * distance. */
#ifndef ZEDNIK_CLEARANCE_H
#define ZEDNIK_CLEARANCE_H

#include "zednik/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The links of SPEC 10.1, in this order. */
#define ZK_LINK_BASE 0
#define ZK_LINK_LOWER_ARM 1
#define ZK_LINK_ELBOW 2
#define ZK_LINK_FOREARM 3

/* "base", "lower_arm", "elbow", "forearm"; "?" outside 0..ZK_NLINKS-1. */
const char *zk_link_name(int link);

/* An obstacle as a request carries it (SPEC 10.2): centre in W, half
 * extents (> 0), orientation (w, x, y, z), unit within 1e-3 (validation
 * normalizes it). */
typedef struct zk_obstacle_t {
    double c[3];
    double h[3];
    double q[4];
} zk_obstacle_t;

/* A prepared box: the world-to-box rotation, a bounding sphere and the
 * world-axis bounding box (both only cull, never decide). */
typedef struct zk_box_t {
    double c[3];
    double h[3];
    double R[3][3];  /* box axes as columns: p_W = c + R p_box */
    double rb;       /* |h|: the bounding sphere's radius about c */
    double lo[3], hi[3]; /* the world-axis bounding box: c -+ |R| h */
    int aligned;     /* 1: R is exactly the identity (no rotation to apply) */
} zk_box_t;

/* Checks o (finite, h > 0, quaternion norm within 1e-3 of 1) and fills
 * out with the normalized orientation. On failure msg names the field:
 * "half extent y: -0.1 must be > 0" (the caller prefixes the obstacle).
 * ZK_EINVAL (NULL), ZK_ENONFINITE or ZK_ERANGE. */
zk_status zk_box_prepare(const zk_obstacle_t *o, zk_box_t *out, char *msg, size_t msglen);

/* Least Euclidean distance between a point of segment [a, b] and a point
 * of the solid box (0 when they meet); exact, no sampling. a == b is a
 * point. */
double zk_segment_box_distance(const double a[3], const double b[3], const zk_box_t *box);

/* The capsules' end points for q (SPEC 10.1): pts[i], pts[i + 1] are link
 * i's segment in W (pts[0] = frame 0 raised by carriage_height, pts[1..4]
 * = origins of frames 1..4). */
zk_status zk_arm_segments(const zk_model_t *m, const double q[ZK_NJ],
                          double pts[ZK_NLINKS + 1][3]);

/* Where a configuration's least clearance is. */
typedef struct zk_clearance_t {
    double clearance;   /* least over links and boxes; +inf without boxes */
    int link;           /* ZK_LINK_*, -1 without boxes */
    int obstacle;       /* index into the boxes, -1 without boxes */
} zk_clearance_t;

/* Clearance of configuration q against n boxes: per_link[i] (may be NULL)
 * the least over the boxes of link i, per_obstacle[i] (may be NULL) which
 * box; least the minimum over the links (ties: the first link, then the
 * first box). A lower bound per link and box (the larger of the bounding
 * spheres' and the world-axis bounding boxes' distances) orders the work:
 * the pair with the least bound is measured first, and every pair whose
 * bound exceeds the least so far is skipped; the answer is the same as
 * without the cull. ZK_EINVAL or ZK_ENONFINITE. */
zk_status zk_clearance(const zk_model_t *m, const double q[ZK_NJ], const zk_box_t *boxes,
                       int n, double per_link[ZK_NLINKS], int per_obstacle[ZK_NLINKS],
                       zk_clearance_t *least);

#ifdef __cplusplus
}
#endif
#endif
