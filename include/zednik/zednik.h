/* zednik/zednik.h - the whole public API of libzednik in one include. */
#ifndef ZEDNIK_ZEDNIK_H
#define ZEDNIK_ZEDNIK_H

#define ZK_VERSION "0.1.0"

#include "zednik/maxima.h"
#include "zednik/criteria.h"
#include "zednik/status.h"
#include "zednik/geometry.h"
#include "zednik/model.h"
#include "zednik/opw.h"
#include "zednik/fk.h"
#include "zednik/ik.h"
#include "zednik/jacobian.h"
#include "zednik/clearance.h"
#include "zednik/request.h"
#include "zednik/intervals.h"
#include "zednik/path.h"
#include "zednik/loss.h"
#include "zednik/nm.h"
#include "zednik/optimize.h"
#include "zednik/exec.h"

#endif
