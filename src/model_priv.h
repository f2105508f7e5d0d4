/* src/model_priv.h - the model's plausibility box, shared by validation
 * (model.c) and the text parser (model_text.c, which names the line). */
#ifndef ZK_MODEL_PRIV_H
#define ZK_MODEL_PRIV_H

#include "strbuf.h"

/* Checks one value of the model against its plausibility range (SPEC
 * 6.6). joint is -1 for the top-level fields ("carriage_height",
 * "cable_limit", "world_base", "tool": a translation component) and 0..6
 * for a row's key ("theta" .. "beta", "min", "max" or "min/max", "vmax").
 * Returns 0 when v is inside; else 1 with "joint 3 vmax: 1e+300 outside
 * (0, 100]" (or "carriage_height: ...") appended to sb. */
int zk__model_check(zk__sb_t *sb, int joint, const char *field, double v);

#endif
