/* src/zk_arm.h - private geometry of the GP180 structure shared by the
 * closed-form FK and IK: the arm plane and frame 3 in DH frame 0 (B).
 *
 * In B (z along the S axis) the arm moves in the plane spanned by z and
 * u = x1 = (cos th1, sin th1, 0), th1 = pi/2 + q1. With phi = q2 - q3:
 *   x3 = sin(phi) u + cos(phi) z,  y3 = (-u_y, u_x, 0),
 *   z3 = -cos(phi) u + sin(phi) z,
 *   P (in-plane) = (a1 + a2 sin q2 + a3 sin phi - d4 cos phi,
 *                   d1 + a2 cos q2 + a3 cos phi + d4 sin phi),
 * and R_3^6 Rx(pi) = Rz(q4) Ry(-q5) Rz(q6). */
#ifndef ZK_ARM_H
#define ZK_ARM_H

static inline void zk__arm_frame3(double ux, double uy, double sp, double cp, double x3[3],
                                  double y3[3], double z3[3])
{
    x3[0] = sp * ux; x3[1] = sp * uy; x3[2] = cp;
    y3[0] = -uy; y3[1] = ux; y3[2] = 0;
    z3[0] = -cp * ux; z3[1] = -cp * uy; z3[2] = sp;
}

#endif
