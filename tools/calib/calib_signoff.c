/* tools/calib/calib_signoff.c - what a commissioner must see before signing a
 * calibration off: the warnings (the filter dropped too many poses, too few
 * remain, a stage cut short, the tracker far from where the setup says, a
 * large reduced chi-square) and the validation split against a tolerance. */
#include "calib/calib.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static void zk__warn(zk_cal_signoff_t *so, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void zk__warn(zk_cal_signoff_t *so, const char *fmt, ...)
{
    if (so->nwarn == ZK_CAL_MAX_WARNINGS) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(so->warning[so->nwarn++], sizeof so->warning[0], fmt, ap);
    va_end(ap);
}

void zk_cal_signoff(const zk_cal_result_t *r, const zk_cal_setup_t *s, int total,
                    zk_cal_signoff_t *so)
{
    so->total = total;
    so->nwarn = 0;
    int dropped = r->filter.missing + r->filter.distance;
    so->drop_share = total > 0 ? (double)dropped / total : 0;
    if (so->drop_share > so->max_drop_share)
        zk__warn(so, "the filter dropped %d of %d poses (%.1f %%, over --max-drop-share %.1f "
                     "%%): %d missing a reflector, %d with inter-reflector distances beyond "
                     "filter_threshold_m (%.3f mm) of their medians; check the tracker's noise, "
                     "the reflectors, the threshold",
                 dropped, total, 100 * so->drop_share, 100 * so->max_drop_share,
                 r->filter.missing, r->filter.distance, s->threshold * 1e3);
    if (r->filter.kept < so->min_poses)
        zk__warn(so, "only %d poses kept after filtering (fewer than --min-poses %d)",
                 r->filter.kept, so->min_poses);
    for (int st = 0; st < 2; st++)
        if (!r->converged[st])
            zk__warn(so, "stage %d stopped at max_iterations (%d) before converging", st + 1,
                     s->max_iter);
    if (s->has_tracker) {
        double d = zk_vec3_dist(r->tracker_w_initial, s->tracker_w);
        if (d > 0.5)
            zk__warn(so, "the fit puts the tracker at (%.3f, %.3f, %.3f) in W, %.2f m from "
                         "tracker_position_world_approx: check the reflector order and the "
                         "joint columns", r->tracker_w_initial[0], r->tracker_w_initial[1],
                     r->tracker_w_initial[2], d);
    }
    if (r->chi2_red[1] > ZK_CAL_CHI2_WARN)
        zk__warn(so, "reduced chi-square %.3g after stage 2 (over %g): the residuals are %.1f "
                     "times the tracker's sigma; something is unmodelled (a sag, a loose "
                     "reflector) or the tracker is noisier than tracker_sigma; trust "
                     "sigma_scaled, not sigma", r->chi2_red[1], ZK_CAL_CHI2_WARN,
                 sqrt(r->chi2_red[1]));
    const zk_cal_stats_t *v = &r->after[1];
    so->pass = isfinite(so->tolerance) && v->n > 0 && v->mean <= so->tolerance &&
               v->max <= so->tolerance;
}
