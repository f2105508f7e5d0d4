/* zednik/criteria.h - the criteria of the loss in one table (SPEC 3, 10.3):
 * their indices, their count and, per criterion, the name every output
 * uses (tables, CSV headers, JSON keys, messages), the unit and what it
 * measures. A new criterion is a row here and in src/criteria.c, its
 * computation in src/loss.c, the wire's arrays in lcmtypes/ and its line
 * in docs/reference.md; the tools, the JSON, the docs check and the Python
 * client read the rest from here (or from the wire's array lengths, which
 * tools/lcm/lcm_conv.c asserts equal ZK_NCRIT). */
#ifndef ZEDNIK_CRITERIA_H
#define ZEDNIK_CRITERIA_H

#ifdef __cplusplus
extern "C" {
#endif

/* Positions in every criteria array (weights, zk_response_t.criteria). */
#define ZK_CRIT_TIME 0
#define ZK_CRIT_COND_T 1
#define ZK_CRIT_COND_R 2
#define ZK_CRIT_LIMITS 3
#define ZK_CRIT_TRACK 4
#define ZK_CRIT_CLEARANCE 5 /* 0.1 m / least clearance; 0 without obstacles */
#define ZK_NCRIT 6          /* criteria of SPEC 3 and clearance (SPEC 10.3) */
/* The criteria every request weights; those after them count only with
 * obstacles, and their weights may be left out (default 1): a request
 * gives ZK_NCRIT_BASE .. ZK_NCRIT weights. */
#define ZK_NCRIT_BASE 5

/* What an infinite value of a criterion says about the path (the message
 * of a loss without a finite value, SPEC 5.2). */
typedef enum zk_crit_inf {
    ZK_CRIT_INF_LIMIT = 0,    /* a joint on its limit */
    ZK_CRIT_INF_SINGULAR = 1, /* a singular configuration */
    ZK_CRIT_INF_NONE = 2      /* nothing named (clearance: a contact is infeasible instead) */
} zk_crit_inf;

/* The strings are in the row (no pointers: the table is read-only data,
 * with no relocation to write, tests/check_core_symbols.sh). */
typedef struct zk_criterion_t {
    char name[16];      /* "time", "cond_t", ...: a C identifier */
    char unit[8];       /* "s", "1" (a ratio), ... */
    char what[128];     /* what it measures, one line */
    int obstacles_only; /* 1: counts only with obstacles (index >= ZK_NCRIT_BASE) */
    zk_crit_inf inf;
} zk_criterion_t;

/* The table, by index (ZK_CRIT_*). */
extern const zk_criterion_t zk_crit_table[ZK_NCRIT];

#ifdef __cplusplus
}
#endif
#endif
