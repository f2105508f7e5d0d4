/* tools/calib/calib_setup.c - the calibration keys of the setup JSON (SPEC
 * 6.7); the cell and pose-set keys are read by poses_gen.c. */
#include "calib/calib.h"
#include "common/json_util.h"

#include <math.h>
#include <string.h>

/* Every key a setup file may hold, calibration's and genposes'. */
static const char *const zk__known[] = {
    "comment", "reflectors_nominal_tool0", "reflector_normals_tool0", "filter_threshold_m",
    "tracker_position_world_approx", "track_reference_set", "rank_tolerance",
    "max_iterations", "tracker_sigma", "cage", "link_radii", "gripper_box_tool0", "sets", NULL};

void zk_cal_setup_default(zk_cal_setup_t *s)
{
    memset(s, 0, sizeof *s);
    s->threshold = ZK_CAL_DEFAULT_THRESHOLD;
    s->rank_tol = ZK_CAL_DEFAULT_RANK_TOL;
    s->max_iter = 100;
    s->sigma_const = ZK_CAL_SIGMA_CONST;
    s->sigma_per_m = ZK_CAL_SIGMA_PER_M;
}

int zk_cal_setup_parse(const char *text, size_t len, zk_cal_setup_t *s, char *msg, size_t cap)
{
    zk_cal_setup_default(s);
    json_t *root = zk_jload(text, len, msg, cap), *v;
    if (!root) return -1;
    int rc = -1;
    if (zk_jknown(root, "setup", zk__known, msg, cap)) goto out;
    v = json_object_get(root, "reflectors_nominal_tool0");
    if (zk_jrows(v, "reflectors_nominal_tool0", &s->refl[0][0], ZK_CAL_NREFL, 3, msg, cap))
        goto out;
    for (int k = 0; k < ZK_CAL_NREFL; k++)
        for (int c = 0; c < 3; c++)
            if (fabs(s->refl[k][c]) > 2.0) {
                char path[48], val[32];
                snprintf(path, sizeof path, "reflectors_nominal_tool0[%d][%d]", k, c);
                snprintf(val, sizeof val, "%g m", s->refl[k][c]);
                zk_jrange(msg, cap, path, val, "within 2 m of the flange");
                goto out;
            }
    for (int a = 0; a < ZK_CAL_NREFL; a++)
        for (int b = a + 1; b < ZK_CAL_NREFL; b++) {
            double d[3];
            zk_vec3_sub(s->refl[a], s->refl[b], d);
            if (zk_vec3_dot(d, d) < 1e-4) {
                snprintf(msg, cap, "reflectors_nominal_tool0: reflectors %d and %d are less "
                         "than 10 mm apart", a + 1, b + 1);
                goto out;
            }
        }
    if ((v = json_object_get(root, "reflector_normals_tool0"))) {
        if (zk_jrows(v, "reflector_normals_tool0", &s->normal[0][0], ZK_CAL_NREFL, 3, msg, cap))
            goto out;
        for (int k = 0; k < ZK_CAL_NREFL; k++) {
            double n = zk_vec3_norm(s->normal[k]);
            if (n < 1e-6) {
                snprintf(msg, cap, "reflector_normals_tool0[%d]: zero vector", k);
                goto out;
            }
            for (int c = 0; c < 3; c++) s->normal[k][c] /= n;
        }
    }
    if ((v = json_object_get(root, "filter_threshold_m")) &&
        zk_jreal(v, "filter_threshold_m", 1e-6, 0.1, &s->threshold, msg, cap))
        goto out;
    if ((v = json_object_get(root, "tracker_position_world_approx"))) {
        if (zk_jnums(v, "tracker_position_world_approx", s->tracker_w, 3, msg, cap)) goto out;
        s->has_tracker = 1;
    }
    if ((v = json_object_get(root, "track_reference_set"))) {
        if (json_is_null(v)) s->free_all_track_offsets = 1;
        else if (!json_is_string(v) || json_string_length(v) == 0 ||
                 json_string_length(v) >= ZK_CAL_NAME_MAX) {
            snprintf(msg, cap, "track_reference_set: want a set name or null");
            goto out;
        } else strcpy(s->ref_set, json_string_value(v));
    }
    if ((v = json_object_get(root, "rank_tolerance")) &&
        zk_jreal(v, "rank_tolerance", 1e-14, 1e-2, &s->rank_tol, msg, cap))
        goto out;
    if ((v = json_object_get(root, "max_iterations")) &&
        zk_jint(v, "max_iterations", 1, 1000, &s->max_iter, msg, cap))
        goto out;
    if ((v = json_object_get(root, "tracker_sigma"))) {
        double sg[2];
        if (zk_jnums(v, "tracker_sigma", sg, 2, msg, cap)) goto out;
        if (!(sg[0] >= 1e-7 && sg[0] <= 1e-2) || !(sg[1] >= 0 && sg[1] <= 1e-3)) {
            snprintf(msg, cap, "tracker_sigma: want [m, m per m] with 1e-7 <= m <= 0.01 and "
                     "0 <= m per m <= 0.001 (the AT403: [15e-6, 6e-6])");
            goto out;
        }
        s->sigma_const = sg[0];
        s->sigma_per_m = sg[1];
    }
    rc = 0;
out:
    json_decref(root);
    return rc;
}
