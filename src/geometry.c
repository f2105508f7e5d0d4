/* src/geometry.c - poses, quaternions, rigid transforms and rotation vectors
 * (public API; the inline vector helpers are in the header). */
#include "zednik/geometry.h"
#include "zk_math.h"

zk_status zk_pose_normalize(const zk_pose_t *in, zk_pose_t *out)
{
    if (!in || !out) return ZK_EINVAL;
    if (!zk__all_finite(in->p, 3) || !zk__all_finite(in->q, 4)) return ZK_ENONFINITE;
    double n = zk_quat_norm(in->q);
    if (!(fabs(n - 1.0) <= ZK_QUAT_NORM_TOL)) return ZK_EQUAT;
    for (int i = 0; i < 3; i++) out->p[i] = in->p[i];
    for (int i = 0; i < 4; i++) out->q[i] = in->q[i] / n;
    return ZK_OK;
}

void zk_tf_from_pose(const zk_pose_t *pose, zk_tf_t *out)
{
    double w = pose->q[0], x = pose->q[1], y = pose->q[2], z = pose->q[3];
    out->R[0][0] = 1 - 2 * (y * y + z * z);
    out->R[0][1] = 2 * (x * y - w * z);
    out->R[0][2] = 2 * (x * z + w * y);
    out->R[1][0] = 2 * (x * y + w * z);
    out->R[1][1] = 1 - 2 * (x * x + z * z);
    out->R[1][2] = 2 * (y * z - w * x);
    out->R[2][0] = 2 * (x * z - w * y);
    out->R[2][1] = 2 * (y * z + w * x);
    out->R[2][2] = 1 - 2 * (x * x + y * y);
    for (int i = 0; i < 3; i++) out->p[i] = pose->p[i];
}

void zk_pose_from_tf(const zk_tf_t *tf, zk_pose_t *out)
{
    const double (*R)[3] = tf->R;
    double tr = R[0][0] + R[1][1] + R[2][2];
    double w, x, y, z;
    /* Shepperd: divide by the largest of the four candidates. */
    if (tr >= R[0][0] && tr >= R[1][1] && tr >= R[2][2]) {
        double s = 2.0 * sqrt(1.0 + tr);
        w = 0.25 * s;
        x = (R[2][1] - R[1][2]) / s;
        y = (R[0][2] - R[2][0]) / s;
        z = (R[1][0] - R[0][1]) / s;
    } else if (R[0][0] >= R[1][1] && R[0][0] >= R[2][2]) {
        double s = 2.0 * sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);
        w = (R[2][1] - R[1][2]) / s;
        x = 0.25 * s;
        y = (R[0][1] + R[1][0]) / s;
        z = (R[0][2] + R[2][0]) / s;
    } else if (R[1][1] >= R[2][2]) {
        double s = 2.0 * sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]);
        w = (R[0][2] - R[2][0]) / s;
        x = (R[0][1] + R[1][0]) / s;
        y = 0.25 * s;
        z = (R[1][2] + R[2][1]) / s;
    } else {
        double s = 2.0 * sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]);
        w = (R[1][0] - R[0][1]) / s;
        x = (R[0][2] + R[2][0]) / s;
        y = (R[1][2] + R[2][1]) / s;
        z = 0.25 * s;
    }
    double n = sqrt(w * w + x * x + y * y + z * z);
    /* q and -q are one rotation: print one of them (SPEC 6.3), w > 0, or
     * at w = 0 (either sign) the first nonzero of x, y, z > 0, so one
     * rotation prints one way and never as -0 */
    if (w < 0 || (w == 0 && (x < 0 || (x == 0 && (y < 0 || (y == 0 && z < 0)))))) n = -n;
    out->q[0] = w == 0 ? 0.0 : w / n;
    out->q[1] = x / n; out->q[2] = y / n; out->q[3] = z / n;
    for (int i = 0; i < 3; i++) out->p[i] = tf->p[i];
}

void zk_tf_mul(const zk_tf_t *a, const zk_tf_t *b, zk_tf_t *out)
{
    zk_tf_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            r.R[i][j] = a->R[i][0] * b->R[0][j] + a->R[i][1] * b->R[1][j] +
                        a->R[i][2] * b->R[2][j];
        r.p[i] = a->R[i][0] * b->p[0] + a->R[i][1] * b->p[1] + a->R[i][2] * b->p[2] +
                 a->p[i];
    }
    *out = r;
}

void zk_tf_inv(const zk_tf_t *a, zk_tf_t *out)
{
    zk_tf_t r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.R[i][j] = a->R[j][i];
    zk_rot_tapply(a->R, a->p, r.p);
    for (int i = 0; i < 3; i++) r.p[i] = -r.p[i];
    *out = r;
}

void zk_rot_apply(const double R[3][3], const double v[3], double out[3])
{
    double x = R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2];
    double y = R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2];
    double z = R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2];
    out[0] = x; out[1] = y; out[2] = z;
}

void zk_tf_apply(const zk_tf_t *T, const double p[3], double out[3])
{
    zk_rot_apply(T->R, p, out);
    for (int i = 0; i < 3; i++) out[i] += T->p[i];
}

void zk_tf_identity(zk_tf_t *out)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) out->R[i][j] = (i == j) ? 1.0 : 0.0;
        out->p[i] = 0.0;
    }
}

void zk_tf_distance(const zk_tf_t *a, const zk_tf_t *b, double *dpos, double *drot)
{
    if (dpos) *dpos = zk_vec3_dist(a->p, b->p);
    if (drot) *drot = zk__rot_angle_between(a->R, b->R);
}

void zk_rot_exp(const double w[3], double E[3][3])
{
    double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) E[i][j] = i == j ? 1 : 0;
    if (!(th > 0)) return;
    double k[3] = {w[0] / th, w[1] / th, w[2] / th}, s = sin(th), c = 1 - cos(th);
    double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double K2 = 0;
            for (int l = 0; l < 3; l++) K2 += K[i][l] * K[l][j];
            E[i][j] += s * K[i][j] + c * K2;
        }
}

void zk_rot_log(const double R[3][3], double w[3])
{
    double c = fmax(-1.0, fmin(1.0, 0.5 * (R[0][0] + R[1][1] + R[2][2] - 1)));
    double th = acos(c);
    double v[3] = {R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1]};
    double s = sin(th);
    if (th < 1e-12) {
        for (int i = 0; i < 3; i++) w[i] = 0.5 * v[i];
    } else if (s > 1e-6) {
        for (int i = 0; i < 3; i++) w[i] = th / (2 * s) * v[i];
    } else { /* near pi: the axis from the largest diagonal entry */
        int i = R[0][0] > R[1][1] ? (R[0][0] > R[2][2] ? 0 : 2) : (R[1][1] > R[2][2] ? 1 : 2);
        double a[3];
        a[i] = sqrt(fmax(0, 0.5 * (R[i][i] + 1)));
        for (int j = 0; j < 3; j++)
            if (j != i) a[j] = (R[i][j] + R[j][i]) / (4 * a[i]);
        for (int j = 0; j < 3; j++) w[j] = th * a[j];
    }
}
