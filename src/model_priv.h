/* src/model_priv.h - the model's plausibility box, shared by validation
 * (model.c) and the text parser (model_text.c, which names the line). */
#ifndef ZK_MODEL_PRIV_H
#define ZK_MODEL_PRIV_H

#include "strbuf.h"
#include "zednik/model.h"

/* The capsule radii of SPEC 10.1 (base, lower_arm, elbow, forearm) and
 * their model-file keys (top level); a file without them gets these. */
static const double zk__default_radius[ZK_NLINKS] = {0.30, 0.15, 0.15, 0.12};
static const char zk__radius_key[ZK_NLINKS][20] = {"radius_base", "radius_lower_arm",
                                                  "radius_elbow", "radius_forearm"};

static inline void zk__model_default_radii(zk_model_t *m)
{
    for (int l = 0; l < ZK_NLINKS; l++) m->link_radius[l] = zk__default_radius[l];
}

/* Checks one value of the model against its plausibility range (SPEC
 * 6.6). joint is -1 for the top-level fields ("carriage_height",
 * "cable_limit", "world_base", "tool": a translation component) and 0..6
 * for a row's key ("theta" .. "beta", "min", "max" or "min/max", "vmax");
 * the radii ("radius_base" ..) are top-level fields in (0, 1] m.
 * Returns 0 when v is inside; else 1 with "joint 3 vmax: 1e+300 outside
 * (0, 100]" (or "carriage_height: ...") appended to sb. */
int zk__model_check(zk__sb_t *sb, int joint, const char *field, double v);

#endif
