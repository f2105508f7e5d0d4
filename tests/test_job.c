/* tests/test_job.c - the job file (SPEC 11.1) and its generator (SPEC 11.2)
 * beyond section 8: every reader error one key at a time (a table), the
 * defaults, the shipped examples (cycle counts, openings, a non-5 x 4
 * staircase, three pallets' extra groups, an angled wall's orientation),
 * openings skipped and the wall's obstacles as runs around an opening by
 * hand on a small wall, and the check (SPEC 11.3) naming an unreachable
 * row's pairs; the check's failures by kind and the baseline chain's
 * cycles without a feasible path by reason (SPEC 11.5); the generator's
 * pose labels (every message's names) against where the poses are. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "jobs/job.h"

static zk_model_t M;

/* A job from its walls, pallets and further top-level keys. */
static int parse(const char *walls, const char *pallets, const char *extra, zk_job_t *j, char *msg, size_t cap)
{
    char text[2048];
    snprintf(text, sizeof text, "{\"format\": \"zednik-job-1\", \"walls\": [%s], \"pallets\": [%s]%s}", walls,
             pallets, extra);
    return zk_job_parse(text, strlen(text), j, msg, cap);
}

#define P2 "{}, {\"centre_x\": -0.7}"
/* the two long refusals of 11.4, by their values */
#define ZK_T_OUTSIDE(o, ulen, ztop)                                                                     \
    "walls[0].openings[0]: [" o "] lies outside the wall: want [u0, u1, z0, z1] in metres, u along "     \
    "the wall from its start within [0, " ulen "] (pairs x 2 L), z from the floor within [0, " ztop "] " \
    "(rows x H)"
#define ZK_T_PERP(deg)                                                                                 \
    "walls[0].face: missing (want \"left\" or \"right\" of the laying direction, the face the robot " \
    "works from; direction_deg " deg " is within 10 deg of perpendicular to the track, so no face is "  \
    "toward its axis)"

static void test_errors(void **st)
{
    (void)st;
    static const struct {
        const char *walls, *pallets, *extra, *want;
    } cases[] = {
        {"{}", P2, ", \"colour\": 1", "job: unknown key 'colour'"},
        {"{}", P2, ", \"model\": 3",
         "model: want a shipped model's name or a path relative to the job file (a string of 1 to 255 bytes)"},
        {"{}", P2, ", \"model\": \"\"",
         "model: want a shipped model's name or a path relative to the job file (a string of 1 to 255 bytes)"},
        {"{}", P2, ", \"format\": 1", "JSON line 1 column 87: duplicate object key near '\"format\"'"},
        {"{}", P2, ", \"brick\": [0.25, 0.3]", "brick: want an array of 3 numbers, got 2"},
        {"{}", P2, ", \"brick\": [0.25, -0.3, 0.25]", "brick[1]: -0.3 must be > 0"},
        {"{}", P2, ", \"brick\": [0.25, \"0.3\", 0.25]", "brick[1]: want a number"},
        {"{}", P2, ", \"brick\": [1e999, 0.3, 0.25]", "JSON line 1 column 94: real number overflow near '1e999'"},
        {"{}", P2, ", \"flange_above_top\": -0.01", "flange_above_top: -0.01 must be >= 0"},
        {"{}", P2, ", \"approach\": [0.35, 0.35]", "approach: want an array of 3 numbers, got 2"},
        {"{}", P2, ", \"depart\": -0.35", "depart: -0.35 must be >= 0"},
        {"{}", P2, ", \"depart\": true", "depart: want a number"},
        {"", P2, "", "walls: want an array of 1 to 16 walls, got 0"},
        {"{}, 3", P2, "", "walls[1]: want an object"},
        {"{\"lenght\": 4}", P2, "", "walls[0]: unknown key 'lenght'"},
        {"{}, {\"direction_deg\": 195}", P2, "", "walls[1].direction_deg: 195 must be within (-180, 180]"},
        {"{\"direction_deg\": -180}", P2, "", "walls[0].direction_deg: -180 must be within (-180, 180]"},
        /* SPEC 11.4: within 10 deg of perpendicular the face is the user's */
        {"{\"direction_deg\": -90}", P2, "",
         ZK_T_PERP("-90")},
        {"{\"direction_deg\": 80.5}", P2, "",
         ZK_T_PERP("80.5")},
        {"{\"face\": \"inside\"}", P2, "", "walls[0].face: want \"left\" or \"right\" (of the laying direction)"},
        {"{\"face\": 1}", P2, "", "walls[0].face: want \"left\" or \"right\" (of the laying direction)"},
        {"{\"start\": [3.0, 0.0], \"pairs\": 2}", P2, "",
         "walls[0].face: missing (want \"left\" or \"right\" of the laying direction; the wall's midpoint is on the "
         "track axis, so no face is toward it)"},
        {"{\"start\": [-2.0]}", P2, "", "walls[0].start: want an array of 2 numbers, got 1"},
        {"{\"pairs\": 0}", P2, "", "walls[0].pairs: 0 must be within [1, 100]"},
        {"{\"pairs\": 8.5}", P2, "", "walls[0].pairs: want an integer"},
        {"{\"rows\": 0}", P2, "", "walls[0].rows: 0 must be within [1, 100]"},
        {"{\"rows\": \"10\"}", P2, "", "walls[0].rows: want an integer"},
        {"{\"even_row_shift\": null}", P2, "", "walls[0].even_row_shift: want a number"},
        {"{\"openings\": {}}", P2, "", "walls[0].openings: want an array of at most 32 [u0, u1, z0, z1]"},
        {"{\"openings\": [[1, 2, 0]]}", P2, "", "walls[0].openings[0]: want an array of 4 numbers, got 3"},
        {"{\"openings\": [[1, 2, 0, 1], [2, 2, 0, 1]]}", P2, "", "walls[0].openings[1]: u0 2 must be < u1 2"},
        {"{\"openings\": [[1, 2, 1, 0.5]]}", P2, "", "walls[0].openings[0]: z0 1 must be < z1 0.5"},
        {"{\"openings\": [[0, 4, 0, 2.5]]}", P2, "", "walls: every pair overlaps an opening: nothing to lay"},
        /* SPEC 11.4: an opening (partly) outside its wall is refused, not
         * ignored: millimetres for metres, beyond the ends, the top, the floor */
        {"{\"openings\": [[2250, 3250, 0, 1500]]}", P2, "",
         ZK_T_OUTSIDE("2250, 3250, 0, 1500", "4", "2.5")},
        {"{\"openings\": [[-0.1, 1, 0, 1]]}", P2, "",
         ZK_T_OUTSIDE("-0.1, 1, 0, 1", "4", "2.5")},
        {"{\"pairs\": 4, \"openings\": [[1, 2.01, 0, 1]]}", P2, "",
         ZK_T_OUTSIDE("1, 2.01, 0, 1", "2", "2.5")},
        {"{\"rows\": 4, \"openings\": [[1, 2, 0.5, 1.25]]}", P2, "",
         ZK_T_OUTSIDE("1, 2, 0.5, 1.25", "4", "1")},
        {"{\"openings\": [[1, 2, -0.5, 1]]}", P2, "",
         ZK_T_OUTSIDE("1, 2, -0.5, 1", "4", "2.5")},
        {"{}", "", "", "pallets: want an array of 1 to 12 pallets, got 0"},
        {"{}", "{}", "", "pallets: 40 pairs for the walls' 80 laid pairs"},
        {"{}", "{}, {\"size\": 3}", "", "pallets[1]: unknown key 'size'"},
        {"{}", "{}, {\"depth_rows\": 0}", "", "pallets[1].depth_rows: 0 must be within [1, 32]"},
        {"{}", "{}, {\"layers\": 33}", "", "pallets[1].layers: 33 must be within [1, 32]"},
        {"{}", "{}, {\"base\": -0.15}", "", "pallets[1].base: -0.15 must be >= 0"},
        {"{}", "{}, {\"centre_x\": \"left\"}", "", "pallets[1].centre_x: want a number"},
        {"{}", "{}, {\"near_edge_y\": 0.5}", "",
         "pallets[1].near_edge_y: 0.5 must be < 0 (a pallet on the -y side; \"side\": \"+y\" stands it on the other)"},
        {"{}", "{}, {\"side\": \"+y\"}", "", "pallets[1].near_edge_y: -1 must be > 0 (a pallet on the +y side)"},
        {"{}", "{}, {\"side\": \"y\"}", "", "pallets[1].side: want \"-y\" or \"+y\" (of the track axis)"},
        {"{}", "{}, {\"side\": -1}", "", "pallets[1].side: want \"-y\" or \"+y\" (of the track axis)"},
        /* SPEC 11.4: values that would make an invalid obstacle, by key */
        {"{}", "{}, {\"base\": 0}", "",
         "pallets[1].base: 0 m must be >= 0.001 m (1 mm) with obstacles on: the pallet's base is an obstacle box"},
        {"{}", "{}, {\"base\": 1e-300}", "",
         "pallets[1].base: 1e-300 m must be >= 0.001 m (1 mm) with obstacles on: the pallet's base is an obstacle box"},
        {"{}", P2, ", \"brick\": [0.25, 1e-9, 0.25]", "brick[1]: 1e-09 m must be >= 0.001 m (1 mm): want metres"},
        {"{}", P2, ", \"brick\": [0.25, 0.3, 0.0009]", "brick[2]: 0.0009 m must be >= 0.001 m (1 mm): want metres"},
        {"{}", P2, ", \"nozzle\": {\"position\": [2.2, 0, -1]}", "nozzle.position[2]: -1 must be > 0 (above the floor)"},
        {"{}", P2, ", \"nozzle\": {\"position\": [2.2, 0, 1e-9]}",
         "nozzle.position[2]: 1e-09 m must be >= 0.001 m (1 mm; its stand is an obstacle)"},
        {"{}", "{}, {\"centre_x\": 1.8}", "",
         "nozzle.position[0]: 2.2 must be larger than pallets[1].centre_x + 2 L = 2.3"},
        {"{}", P2, ", \"nozzle\": {\"position\": [1.0, 0, 1.0]}",
         "nozzle.position[0]: 1 must be larger than pallets[0].centre_x + 2 L = 1.2"},
        {"{}", P2, ", \"nozzle\": [2.2, 0, 1]", "nozzle: want an object"},
        {"{}", P2, ", \"nozzle\": {\"height\": 1}", "nozzle: unknown key 'height'"},
        {"{}", P2, ", \"nozzle\": {\"pass_half\": -0.4}", "nozzle.pass_half: -0.4 must be >= 0"},
        {"{}", P2, ", \"nozzle\": {\"depart\": [1.6, 1.0]}", "nozzle.depart: want an array of 3 numbers, got 2"},
        {"{}", P2, ", \"pallet_helpers\": {\"x\": 1}", "pallet_helpers: unknown key 'x'"},
        {"{}", P2, ", \"pallet_helpers\": {\"depart_dx\": -0.6}", "pallet_helpers.depart_dx: -0.6 must be >= 0"},
        {"{}", P2, ", \"pallet_helpers\": {\"z\": \"high\"}", "pallet_helpers.z: want a number"},
        {"{}", P2, ", \"request\": {\"weights\": [1]}", "request: unknown key 'weights'"},
        {"{}", P2, ", \"request\": {\"criteria_coefficients\": [1, 1, 1, 1]}",
         "request.criteria_coefficients: want an array of 5 or 6 numbers, got 4"},
        {"{}", P2, ", \"request\": {\"criteria_coefficients\": [1, 1, 1, 1, 1, 1, 1]}",
         "request.criteria_coefficients: want an array of 5 or 6 numbers, got 7"},
        {"{}", P2, ", \"request\": {\"criteria_coefficients\": [1, 1, -1, 1, 1]}",
         "request.criteria_coefficients[2]: -1 outside [0, 1e+06]"},
        {"{}", P2, ", \"request\": {\"criteria_coefficients\": [1, 1, 1, 1, 1, 2e6]}",
         "request.criteria_coefficients[5]: 2000000 outside [0, 1e+06]"},
        {"{}", P2, ", \"request\": {\"max_feval\": 0}", "request.max_feval: 0 must be >= 1"},
        /* the library's limits (one source), the reader's only an int's */
        {"{}", P2, ", \"request\": {\"max_feval\": 100001}", "request.max_feval: 100001 exceeds the maximum 100000"},
        {"{}", P2, ", \"request\": {\"max_feval\": 3000000000}",
         "request.max_feval: 3000000000 must be within [-1000000000, 1000000000]"},
        {"{}", P2, ", \"request\": {\"accel_factor\": -1}",
         "request.accel_factor: -1 1/s: want 0 (the model's amax only) or within [0.001, 1000]"},
        {"{}", P2, ", \"request\": {\"interpolation_points\": 33}",
         "request.interpolation_points: 33 outside [0, 32]"},
        {"{}", P2, ", \"request\": {\"time_limit_s\": 0}", "request.time_limit_s: 0 outside (0, 3600]"},
        {"{}", P2, ", \"request\": {\"time_limit_s\": 4000}", "request.time_limit_s: 4000 outside (0, 3600]"},
        {"{}", P2, ", \"request\": {\"extaxis_bounds\": [1, -1]}", "request.extaxis_bounds: [1, -1] is inverted"},
        {"{}", P2, ", \"request\": {\"obstacles\": \"yes\"}", "request.obstacles: want true or false"},
        {"{}", P2, ", \"request\": {\"clearance_margin\": -0.1}", "request.clearance_margin: -0.1 m outside [0, 1]"},
        {"{}", P2, ", \"request\": {\"clearance_margin\": 5}", "request.clearance_margin: 5 m outside [0, 1]"},
        {"{}", P2, ", \"request\": {\"criteria_coefficients\": [0, 0, 0, 0, 0, 0]}",
         "request.criteria_coefficients: all zero"},
        /* issue 19: the library's rule, once, naming the key: the sixth
         * weight counts only with obstacles; values past a bound visibly
         * past it */
        {"{}", P2, ", \"request\": {\"criteria_coefficients\": [0, 0, 0, 0, 0, 1], \"obstacles\": false}",
         "request.criteria_coefficients: all zero (the sixth counts only with obstacles)"},
        {"{}", P2, ", \"request\": {\"criteria_coefficients\": [1e7, 1, 1, 1, 1]}",
         "request.criteria_coefficients[0]: 10000000 outside [0, 1e+06]"},
        {"{}", P2, ", \"request\": {\"clearance_margin\": 1.0000001}",
         "request.clearance_margin: 1.0000001 m outside [0, 1]"},
        {"{}", P2, ", \"request\": {\"time_limit_s\": 3600.0000000000005}",
         "request.time_limit_s: 3600.0000000000005 outside (0, 3600]"},
        /* a brick or coordinate that would make every derived position or
         * obstacle invalid is blamed on its key, not on a wall's y = -nan */
        {"{}", P2, ", \"brick\": [1e308, 0.3, 0.25]", "brick[0]: 1e+308 m must be <= 2 m: want metres"},
        {"{}", P2, ", \"brick\": [0.25, 2.0000000000000004, 0.25]", "brick[1]: 2.0000000000000004 m must be <= 2 m: want metres"},
        {"{\"start\": [-2, 1e300]}", P2, "", "walls[0].start[1]: 1e+300 m must be within [-100, 100] m (the cell's size): want metres"},
        {"{}", "{}, {\"centre_x\": -1e200}", "", "pallets[1].centre_x: -1e+200 m must be within [-100, 100] m (the cell's size): want metres"},
        {"{}", P2, ", \"nozzle\": {\"position\": [2.2, 0, 0]}", "nozzle.position[2]: 0 must be > 0 (above the floor)"},
        {"{}", P2, ", \"nozzle\": {\"position\": [1e300, 0, 1]}",
         "nozzle.position[0]: 1e+300 m must be within [-100, 100] m (the cell's size): want metres"},
        {"{}", P2, ", \"pallet_helpers\": {\"z\": 100.00000000000001}",
         "pallet_helpers.z: 100.00000000000001 m must be within [-100, 100] m (the cell's size): want metres"},
        {"{}", P2, ", \"baseline\": {\"follow_from_row\": 0}", "baseline.follow_from_row: 0 must be within [1, 101]"},
        {"{}", P2, ", \"baseline\": {\"track\": \"0\"}", "baseline.track: want a number"},
        {"{}", P2, ", \"baseline\": {\"follow_offset\": -0.7}", "baseline.follow_offset: -0.7 must be >= 0"},
        {"{}", P2, ", \"baseline\": {\"rule\": 1}", "baseline: unknown key 'rule'"},
    };
    char msg[ZK_MSG_MAX];
    zk_job_t j;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        memset(msg, 0, sizeof msg);
        if (parse(cases[i].walls, cases[i].pallets, cases[i].extra, &j, msg, sizeof msg) != -1)
            fail_msg("case %zu (%s): accepted", i, cases[i].want);
        if (strcmp(msg, cases[i].want)) fail_msg("case %zu: '%s', want '%s'", i, msg, cases[i].want);
        assert_null(j.cycles);
    }
    /* the format, required and exact; the top level an object */
    static const struct {
        const char *text, *want;
    } whole[] = {
        {"{\"walls\": [{}], \"pallets\": [{}, {}]}", "format: missing (want \"zednik-job-1\")"},
        {"{\"format\": \"zednik-job-2\", \"walls\": [{}], \"pallets\": [{}, {}]}", "format: want \"zednik-job-1\""},
        {"{\"format\": \"zednik-job-1\", \"pallets\": [{}, {}]}", "walls: missing (want an array of 1 to 16 walls)"},
        {"{\"format\": \"zednik-job-1\", \"walls\": [{}]}", "pallets: missing (want an array of 1 to 12 pallets)"},
        {"[1]", "JSON line 1 column 1: want an object"},
        {"\n  [1]", "JSON line 2 column 3: want an object"}, /* where the root starts */
        {"{\"format\": ", "JSON line 1 column 11: unexpected token near end of file"},
        {"{\"format\": \"zednik-job-1\",\n \"walls\": [{}],\n \"pallets\": [{}, {}],,}",
         "JSON line 3 column 22: string or '}' expected near ','"},
    };
    for (size_t i = 0; i < sizeof whole / sizeof whole[0]; i++) {
        assert_int_equal(zk_job_parse(whole[i].text, strlen(whole[i].text), &j, msg, sizeof msg), -1);
        if (strcmp(msg, whole[i].want)) fail_msg("whole %zu: '%s', want '%s'", i, msg, whole[i].want);
    }
    /* the base of the table is fine */
    assert_int_equal(parse("{}", P2, "", &j, msg, sizeof msg), 0);
    assert_int_equal(j.n_cycles, 80);
    zk_job_free(&j);
}

static void test_defaults(void **st)
{
    (void)st;
    /* every key but format, walls and pallets has SPEC 11.1's default:
     * the shortest job equals the shipped section-8 file, except that
     * its request asks for obstacles */
    zk_job_t a, b;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{}", P2, "", &a, msg, sizeof msg), 0);
    assert_int_equal(zk_job_section8(&b, msg, sizeof msg), 0);
    assert_int_equal(a.obstacles, 1);
    assert_int_equal(b.obstacles, 0);
    assert_int_equal(a.n_weights, 6);
    a.obstacles = 0;
    assert_int_equal(a.n_cycles, b.n_cycles);
    assert_memory_equal(a.cycles, b.cycles, (size_t)a.n_cycles * sizeof a.cycles[0]);
    zk_job_cycle_t *ca = a.cycles, *cb = b.cycles;
    a.cycles = b.cycles = NULL;
    assert_memory_equal(&a, &b, sizeof a);
    a.cycles = ca;
    b.cycles = cb;
    /* criteria_coefficients: 5 entries leave the sixth at 1 */
    zk_job_free(&a);
    assert_int_equal(parse("{}", P2, ", \"request\": {\"criteria_coefficients\": [2, 1, 1, 1, 3]}", &a, msg,
                           sizeof msg), 0);
    zk_request_t *r = calloc(1, sizeof *r);
    assert_int_equal(zk_job_request(&a, &M, 1, NULL, 0, r, msg, sizeof msg), 0);
    assert_true(r->weights[0] == 2 && r->weights[4] == 3);
    if (ZK_NCRIT > 5) assert_true(r->weights[ZK_NCRIT - 1] == 1);
    free(r);
    zk_job_free(&a);
    zk_job_free(&b);
}

static int load(const char *path, zk_job_t *j)
{
    char msg[ZK_MSG_MAX];
    if (zk_job_load(path, j, msg, sizeof msg)) fail_msg("%s", msg);
    return j->n_cycles;
}

/* The rotation of a unit quaternion (w, x, y, z): column c is R e_c. */
static void rot(const double q[4], double R[3][3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0][0] = 1 - 2 * (y * y + z * z), R[0][1] = 2 * (x * y - w * z), R[0][2] = 2 * (x * z + w * y);
    R[1][0] = 2 * (x * y + w * z), R[1][1] = 1 - 2 * (x * x + z * z), R[1][2] = 2 * (y * z - w * x);
    R[2][0] = 2 * (x * z - w * y), R[2][1] = 2 * (y * z + w * x), R[2][2] = 1 - 2 * (x * x + y * y);
}

static void test_door_window(void **st)
{
    (void)st;
    zk_job_t j;
    /* 8 pairs x 8 rows; the door (u 2.25-3.25, z 0-1.5) takes pairs 4-6 of
     * rows 1-6 (odd rows [2, 2.5] .. [3, 3.5], even ones shifted by
     * -0.125: [1.875, 2.375] .. [2.875, 3.375]), the window (u 0.75-1.75,
     * z 1-1.75) pairs 1-3 of rows 5-7: 18 + 9 = 27 of 64 */
    assert_int_equal(load("jobs/door_window.json", &j), 37);
    assert_int_equal(j.n_skipped, 27);
    int per_row[9] = {0};
    for (int i = 0; i < j.n_cycles; i++) per_row[j.cycles[i].row]++;
    int want[9] = {0, 5, 5, 5, 5, 2, 2, 5, 8};
    assert_memory_equal(per_row, want, sizeof want);
    /* three 3 x 3 pallets (18 pairs each), in list order at x 1.2, 0, -1.2:
     * the staircase of a 3 x 3 pallet (layer from the top, depth row) */
    static const int stairs[3][3] = {{1, 3, 6}, {2, 5, 8}, {4, 7, 9}};
    for (int i = 0; i < j.n_cycles; i++) {
        const zk_job_cycle_t *c = &j.cycles[i];
        assert_int_equal(c->pallet, i / 18);
        assert_int_equal(c->position, (i % 18) / 2 + 1);
        assert_int_equal(stairs[3 - c->layer][c->depth - 1], c->position);
        /* extra groups: the pallets between this one and the nozzle */
        assert_int_equal(c->n_extra, c->pallet);
        assert_int_equal(c->n_groups, 3 + c->pallet);
    }
    /* cycle 37: the third pallet's first pair; extras toward the nozzle:
     * the pallet at x 0 (its right depart 0.6), then at 1.2 (1.8) */
    zk_request_t *r = calloc(1, sizeof *r);
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_job_request(&j, &M, 37, NULL, 1, r, msg, sizeof msg), 0);
    int sizes[5] = {3, 1, 1, 5, 3}, lin[5] = {0, 1, 1, 1, 1};
    assert_int_equal(r->n_groups, 5);
    assert_memory_equal(r->group_sizes, sizes, sizeof sizes);
    assert_memory_equal(r->lin_interpolation, lin, sizeof lin);
    zk_assert_near(r->poses[1].p[0], -1.2, 1e-12, "the third pallet's approach");
    zk_assert_near(r->poses[2].p[0], -0.95, 1e-12, "its right pair");
    zk_assert_near(r->poses[2].p[1], -1.15, 1e-12, "depth row 1");
    zk_assert_near(r->poses[2].p[2], 0.15 + 3 * 0.25 + 0.05, 1e-12, "layer 3's top");
    zk_assert_near(r->poses[4].p[0], 0.6, 1e-12, "extra 1: the pallet at 0");
    zk_assert_near(r->poses[5].p[0], 1.8, 1e-12, "extra 2: the pallet at 1.2");
    assert_int_equal(zk_request_validate(r, &M, msg, sizeof msg), ZK_OK);
    free(r);
    zk_job_free(&j);
    /* the pallets' order is the list's, the extras the geometry's */
    assert_int_equal(parse("{\"rows\": 2}", "{\"centre_x\": 0}, {\"centre_x\": 1.2}, {\"centre_x\": -1.2}", "", &j, msg,
                           sizeof msg), 0);
    assert_int_equal(j.n_cycles, 16);
    assert_int_equal(j.cycles[0].n_extra, 1); /* x 0: the one at 1.2 */
    zk_job_free(&j);
}

static void test_small_wall_openings(void **st)
{
    (void)st;
    /* 4 pairs x 3 rows, opening u (0.6, 1.4), z (0.3, 0.6). Row 1 (z 0-0.25)
     * is below it; row 2 (even, footprints [-0.125, 0.375], [0.375, 0.875],
     * [0.875, 1.375], [1.375, 1.875]) loses pairs 1, 2, 3; row 3 (odd,
     * [0, 0.5] .. [1.5, 2]) pairs 1, 2 */
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{\"start\": [-1.0, 2.0], \"pairs\": 4, \"rows\": 3, \"openings\": [[0.6, 1.4, 0.3, 0.6]]}",
                           "{}", "", &j, msg, sizeof msg), 0);
    assert_int_equal(j.n_skipped, 5);
    assert_int_equal(j.n_cycles, 7);
    static const int rp[7][2] = {{1, 0}, {1, 1}, {1, 2}, {1, 3}, {2, 0}, {3, 0}, {3, 3}};
    for (int i = 0; i < 7; i++) {
        assert_int_equal(j.cycles[i].row, rp[i][0]);
        assert_int_equal(j.cycles[i].pair, rp[i][1]);
    }
    /* the obstacles of the last cycle (row 3, pair 3): the runs laid
     * before it (along the wall from x = -1): row 1 whole [0, 2], row 2's
     * pair 0 [-0.125, 0.375], row 3's pair 0 [0, 0.5]; the pallet's base
     * and its 8 stacks (7 of its 40 pairs taken, no column empty); the
     * nozzle's stand */
    zk_obstacle_t ob[ZK_MAX_OBSTACLES];
    int n = zk_job_obstacles(&j, 7, ob, ZK_MAX_OBSTACLES);
    assert_int_equal(n, 3 + 1 + 8 + 1);
    static const double runs[3][4] = {{-1.0, 1.0, 0, 0.25}, {-1.125, -0.625, 0.25, 0.5}, {-1.0, -0.5, 0.5, 0.75}};
    for (int i = 0; i < 3; i++) {
        zk_assert_near(ob[i].c[0] - ob[i].h[0], runs[i][0], 1e-12, "run %d from", i);
        zk_assert_near(ob[i].c[0] + ob[i].h[0], runs[i][1], 1e-12, "run %d to", i);
        zk_assert_near(ob[i].c[1] - ob[i].h[1], 1.85, 1e-12, "run %d near face", i);
        zk_assert_near(ob[i].c[1] + ob[i].h[1], 2.15, 1e-12, "run %d far face", i);
        zk_assert_near(ob[i].c[2] - ob[i].h[2], runs[i][2], 1e-12, "run %d bottom", i);
        zk_assert_near(ob[i].c[2] + ob[i].h[2], runs[i][3], 1e-12, "run %d top", i);
    }
    /* cycle 6 (row 3, pair 0): rows 1 and 2's runs only */
    assert_int_equal(zk_job_obstacles(&j, 6, ob, ZK_MAX_OBSTACLES), 2 + 1 + 8 + 1);
    zk_job_free(&j);
    /* an opening's edge is not its interior: a pair touching it is laid */
    assert_int_equal(parse("{\"pairs\": 4, \"rows\": 4, \"openings\": [[0.5, 1.5, 0.25, 1]]}", "{}", "", &j, msg,
                           sizeof msg), 0);
    /* rows 2 and 4 (shifted) lose pairs 1-3, row 3 pairs 1-2; row 1 only touches it */
    assert_int_equal(j.n_skipped, 8);
    assert_true(j.cycles[3].row == 1 && j.cycles[4].row == 2 && j.cycles[4].pair == 0 && j.cycles[6].pair == 3);
    zk_job_free(&j);
    assert_int_equal(parse("{\"pairs\": 4, \"rows\": 1, \"openings\": [[0.5, 1.5, 0.2, 0.25]]}", "{}", "", &j, msg,
                           sizeof msg), 0);
    assert_int_equal(j.n_skipped, 2); /* [0.5, 1] and [1, 1.5] */
    assert_true(j.cycles[0].pair == 0 && j.cycles[1].pair == 3);
    zk_job_free(&j);
}

static void test_too_many_obstacles(void **st)
{
    (void)st;
    /* one pallet of 32 depth rows x 1 layer: 64 stacks, its base and the
     * nozzle are 66 boxes at cycle 1, more than a request takes */
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{\"rows\": 1}", "{\"depth_rows\": 32, \"layers\": 1}", "", &j, msg, sizeof msg), 0);
    zk_obstacle_t ob[ZK_MAX_OBSTACLES];
    assert_int_equal(zk_job_obstacles(&j, 1, ob, ZK_MAX_OBSTACLES), ZK_MAX_OBSTACLES + 1);
    assert_int_equal(zk_job_obstacles(&j, 1, NULL, 0), 1); /* counting stops past max */
    zk_request_t *r = calloc(1, sizeof *r);
    assert_int_equal(zk_job_request(&j, &M, 1, NULL, 1, r, msg, sizeof msg), -1);
    assert_string_equal(msg, "cycle 1: more than 64 obstacles (the request's maximum)");
    assert_int_equal(zk_job_request(&j, &M, 1, NULL, 0, r, msg, sizeof msg), 0); /* without them it is fine */
    /* one layer: the staircase is the depth rows in order, right pair
     * then left. Cycle 8 (pairs 0..7 taken: depth rows 1-4 empty): row 1's
     * first 7 pairs as one run, the base, 64 - 8 stacks, the nozzle */
    assert_int_equal(zk_job_obstacles(&j, 8, ob, ZK_MAX_OBSTACLES), 1 + 1 + 56 + 1);
    zk_assert_near(ob[2].c[1], -1.0 - 4 * 0.3 - 0.15, 1e-12, "the first stack left: depth row 5");
    free(r);
    zk_job_free(&j);
}

/* Two walls of 8 rows with three narrow openings each: every row is four
 * runs of laid pairs, so the late cycles need more than 64 boxes. zk job
 * check refuses the job when it has obstacles (naming the first such
 * cycle), not zk wall after 72 cycles; without them it passes. */
static void test_check_counts_obstacles(void **st)
{
    (void)st;
#define OPN "\"openings\": [[0.6, 0.85, 0, 2], [1.6, 1.85, 0, 2], [2.6, 2.85, 0, 2]]"
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{\"rows\": 8, " OPN "}, {\"start\": [-2.0, 2.35], \"rows\": 8, " OPN "}", P2, "", &j, msg,
                           sizeof msg),
                     0);
#undef OPN
    assert_int_equal(j.n_cycles, 80);
    zk_obstacle_t ob[ZK_MAX_OBSTACLES];
    int first = 0;
    for (int k = 1; k <= j.n_cycles && !first; k++)
        if (zk_job_obstacles(&j, k, ob, ZK_MAX_OBSTACLES) > ZK_MAX_OBSTACLES) first = k;
    assert_int_equal(first, 73);
    char *buf = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len);
    assert_non_null(out);
    int fails = zk_job_check(&j, &M, out);
    fclose(out);
    /* SPEC 11.4: refused once, naming the cycles and what gives the boxes */
    assert_int_equal(fails, 1);
    assert_int_equal(zk_job_obstacle_overflow(&j, NULL), 1);
    const char *want = "request.obstacles: 8 cycles (73 .. 80) need more obstacle boxes than a request holds (64); "
                       "cycle 78 needs 67: 62 laid-wall runs, the nozzle stand, and the pallets' bases and stacks: "
                       "pallets[0] 1, pallets[1] 3; ";
    assert_memory_equal(buf, want, strlen(want));
    assert_non_null(strchr(buf, '\n'));
    assert_true(strchr(buf, '\n') == buf + len - 1); /* one line */
    free(buf);
    j.obstacles = 0;
    assert_int_equal(zk_job_check(&j, &M, NULL), 0);
    zk_job_free(&j);
}

/* SPEC 11.4: every box has its name, index for index, from the one
 * generator: walls' runs first (their pairs), each pallet's base then its
 * stacks (depth row, side), the nozzle stand last; the names' boxes are
 * where the names say (section 8 with three pallets, every cycle). */
static void test_obstacle_labels(void **st)
{
    (void)st;
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{}", P2 ", {\"centre_x\": -2.0}", "", &j, msg, sizeof msg), 0);
    zk_obstacle_t ob[ZK_MAX_OBSTACLES];
    zk_job_box_label_t lab[ZK_MAX_OBSTACLES];
    double L = j.brick[0], D = j.brick[1];
    for (int k = 1; k <= j.n_cycles; k++) {
        int n = zk_job_obstacles(&j, k, ob, ZK_MAX_OBSTACLES);
        assert_int_equal(zk_job_obstacle_labels(&j, k, lab, ZK_MAX_OBSTACLES), n);
        assert_int_equal(zk_job_obstacle_labels(&j, k, NULL, ZK_MAX_OBSTACLES), n);
        assert_int_equal(lab[n - 1].kind, ZK_JOB_BOX_NOZZLE);
        int kind = ZK_JOB_BOX_WALL, pallet = -1;
        for (int i = 0; i < n - 1; i++) {
            const zk_job_box_label_t *l = &lab[i];
            assert_true(l->kind >= kind && l->kind != ZK_JOB_BOX_NOZZLE); /* walls, then pallets */
            kind = l->kind == ZK_JOB_BOX_WALL ? ZK_JOB_BOX_WALL : ZK_JOB_BOX_PALLET_BASE;
            if (l->kind == ZK_JOB_BOX_WALL) {
                /* the run of pairs pair_lo .. pair_hi of its row, along x */
                double a = -2.0 + (l->row % 2 ? 0 : -0.125) + 2 * L * l->pair_lo;
                double b = -2.0 + (l->row % 2 ? 0 : -0.125) + 2 * L * (l->pair_hi + 1);
                zk_assert_near(ob[i].c[0] - ob[i].h[0], a, 1e-12, "cycle %d box %d from", k, i);
                zk_assert_near(ob[i].c[0] + ob[i].h[0], b, 1e-12, "cycle %d box %d to", k, i);
                zk_assert_near(ob[i].c[2], (l->row - 0.5) * j.brick[2], 1e-12, "cycle %d box %d row", k, i);
                continue;
            }
            const zk_job_pallet_t *p = &j.pallets[l->index];
            if (l->kind == ZK_JOB_BOX_PALLET_BASE) {
                assert_int_equal(l->index, pallet + 1); /* in list order, each once */
                pallet = l->index;
                zk_assert_near(ob[i].c[2] + ob[i].h[2], p->base, 1e-12, "cycle %d base %d top", k, i);
                continue;
            }
            assert_int_equal(l->kind, ZK_JOB_BOX_STACK);
            assert_int_equal(l->index, pallet);
            zk_assert_near(ob[i].c[1], p->near_edge_y - D / 2 - D * (l->row - 1), 1e-12, "cycle %d stack %d y", k, i);
            zk_assert_near(ob[i].c[0], p->centre_x + (l->side ? -L : L), 1e-12, "cycle %d stack %d side", k, i);
        }
        assert_int_equal(pallet, 2);
    }
    char name[96];
    zk_job_obstacle_labels(&j, 12, lab, ZK_MAX_OBSTACLES);
    zk_job_box_name(&lab[0], name, sizeof name);
    assert_string_equal(name, "walls[0] row 1 pairs 0-7");
    zk_job_box_name(&lab[1], name, sizeof name);
    assert_string_equal(name, "walls[0] row 2 pairs 0-2");
    zk_job_box_name(&lab[2], name, sizeof name);
    assert_string_equal(name, "pallets[0] base");
    zk_job_box_name(&lab[4], name, sizeof name);
    assert_string_equal(name, "pallets[0] depth row 1 left stack");
    int n = zk_job_obstacle_labels(&j, 12, lab, ZK_MAX_OBSTACLES);
    zk_job_box_name(&lab[n - 1], name, sizeof name);
    assert_string_equal(name, "the nozzle stand");
    zk_job_free(&j);
}

/* Track bounds beyond the model's limits: one failure naming the key
 * (every cycle's request would be refused by validation otherwise). */
static void test_check_bounds_beyond_limits(void **st)
{
    (void)st;
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{\"rows\": 2}", P2, ", \"request\": {\"extaxis_bounds\": [-100, 100]}", &j, msg, sizeof msg),
                     0);
    char *buf = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len);
    assert_non_null(out);
    assert_int_equal(zk_job_check(&j, &M, out), 1);
    fclose(out);
    assert_string_equal(buf, "request.extaxis_bounds: [-100, 100] outside the track limits [-1.132, 1.203]\n");
    free(buf);
    j.bounds[0] = -1.132, j.bounds[1] = 1.203; /* the limits themselves are fine */
    assert_int_equal(zk_job_check(&j, &M, NULL), 0);
    zk_job_free(&j);
}

static void test_staircase_2x4(void **st)
{
    (void)st;
    /* 2 layers, 4 depth rows: by diagonals, on a diagonal the lower layer
     * first */
    static const int stairs[2][4] = {{1, 3, 5, 7}, {2, 4, 6, 8}};
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{\"pairs\": 4, \"rows\": 4}", "{\"layers\": 2}", "", &j, msg, sizeof msg), 0);
    assert_int_equal(j.n_cycles, 16);
    for (int i = 0; i < 16; i++) {
        const zk_job_cycle_t *c = &j.cycles[i];
        assert_int_equal(c->left_pair, i % 2);
        assert_int_equal(stairs[2 - c->layer][c->depth - 1], i / 2 + 1);
    }
    zk_job_free(&j);
}

static void test_corner(void **st)
{
    (void)st;
    zk_job_t j;
    assert_int_equal(load("jobs/corner.json", &j), 54);
    /* rows first, then the walls in list order, then k */
    assert_true(j.cycles[4].wall == 0 && j.cycles[5].wall == 1 && j.cycles[8].wall == 1 && j.cycles[9].row == 2 &&
                j.cycles[9].wall == 0);
    /* wall 1 at -30 deg: place pose tool0 x = n, y = u, z down */
    double a = -30 * M_PI / 180, u[3] = {cos(a), sin(a), 0}, n[3] = {-sin(a), cos(a), 0};
    zk_request_t *r = calloc(1, sizeof *r);
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_job_request(&j, &M, 7, NULL, 1, r, msg, sizeof msg), 0); /* row 1, wall 1, pair 1 */
    const zk_job_cycle_t *c = &j.cycles[6];
    assert_true(c->wall == 1 && c->row == 1 && c->pair == 1);
    const zk_pose_t *pl = &r->poses[r->n_poses - 2], *ap = &r->poses[r->n_poses - 3], *dp = &r->poses[r->n_poses - 1];
    double R[3][3];
    rot(pl->q, R);
    for (int i = 0; i < 3; i++) {
        zk_assert_near(R[i][0], n[i], 1e-12, "tool0 x = n, component %d", i);
        zk_assert_near(R[i][1], u[i], 1e-12, "tool0 y = u, component %d", i);
        zk_assert_near(R[i][2], i == 2 ? -1 : 0, 1e-12, "tool0 z down, component %d", i);
    }
    /* the pair's centre at c = 0.75 along the wall from (0.6, 2.0), tool0
     * 0.05 above its top; approach +0.35 u -0.35 n +0.2 z, depart -0.35 n */
    zk_assert_near(pl->p[0], 0.6 + 0.75 * u[0], 1e-12, "place x");
    zk_assert_near(pl->p[1], 2.0 + 0.75 * u[1], 1e-12, "place y");
    zk_assert_near(pl->p[2], 0.30, 1e-12, "place z");
    for (int i = 0; i < 2; i++) {
        zk_assert_near(ap->p[i], pl->p[i] + 0.35 * u[i] - 0.35 * n[i], 1e-12, "approach %d", i);
        zk_assert_near(dp->p[i], pl->p[i] - 0.35 * n[i], 1e-12, "depart %d", i);
    }
    zk_assert_near(ap->p[2], 0.50, 1e-12, "approach z");
    assert_memory_equal(ap->q, pl->q, sizeof pl->q);
    /* the foam depart takes this cycle's place orientation */
    assert_memory_equal(r->poses[r->n_poses - 4].q, pl->q, sizeof pl->q);
    /* the laid pairs before it: wall 0's row 1 (5 pairs, [0, 2.5]) and wall
     * 1's pair 0, a box along the wall: x axis u, y axis n */
    const zk_obstacle_t *o = &r->obstacles[1];
    rot(o->q, R);
    for (int i = 0; i < 3; i++) {
        zk_assert_near(R[i][0], u[i], 1e-12, "the run's x = u, component %d", i);
        zk_assert_near(R[i][1], n[i], 1e-12, "the run's y = n, component %d", i);
    }
    zk_assert_near(o->h[0], 0.25, 1e-12, "one pair long");
    zk_assert_near(o->h[1], 0.15, 1e-12, "D / 2 deep");
    zk_assert_near(o->c[0], 0.6 + 0.25 * u[0], 1e-12, "its centre x");
    zk_assert_near(o->c[1], 2.0 + 0.25 * u[1], 1e-12, "its centre y");
    zk_assert_near(r->obstacles[0].h[0], 1.25, 1e-12, "wall 0's row 1");
    assert_int_equal(zk_request_validate(r, &M, msg, sizeof msg), ZK_OK);
    free(r);
    zk_job_free(&j);
}

static void test_check(void **st)
{
    (void)st;
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    /* the shipped jobs are in reach */
    static const char *const shipped[] = {"jobs/section8.json", "jobs/door_window.json", "jobs/corner.json"};
    for (int i = 0; i < 3; i++) { /* jobs/house.json: tests/check_job.sh, natively */
        load(shipped[i], &j);
        assert_int_equal(zk_job_check(&j, &M, NULL), 0);
        zk_job_free(&j);
    }
    /* an eleventh row is out of reach: its place poses at z 2.8 */
    assert_int_equal(parse("{\"rows\": 11}", "{}, {\"centre_x\": -0.7}, {\"centre_x\": -2.0}", "", &j, msg, sizeof msg),
                     0);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    int bad = zk_job_check(&j, &M, f);
    fclose(f);
    assert_true(bad > 0);
    assert_non_null(strstr(buf, "cycle 81: walls[0] row 11 pair 0 place at (-1.7500, 2.0000, 2.8000): no track "
                                "position in [-1, 1] puts its wrist centre in reach (SPEC 4)\n"));
    assert_non_null(strstr(buf, "walls[0] row 11 pair 7 place"));
    assert_null(strstr(buf, "row 10")); /* the rows below are fine */
    int lines = 0;
    for (char *p = buf; *p; p++) lines += *p == '\n';
    assert_int_equal(lines, bad);
    free(buf);
    zk_job_free(&j);
    /* a pallet out of reach is named by pallet, layer, depth row, side */
    assert_int_equal(parse("{\"rows\": 1}", "{\"near_edge_y\": -3.0}", "", &j, msg, sizeof msg), 0);
    buf = NULL;
    f = open_memstream(&buf, &len);
    assert_true(zk_job_check(&j, &M, f) > 0);
    fclose(f);
    assert_non_null(strstr(buf, "cycle 1: pallets[0] layer 5 depth row 1 right pair at (0.9500, -3.1500, 1.4500)"));
    free(buf);
    zk_job_free(&j);
}

/* SPEC 11.4: the lay group of cycle k: tool0 x = n (away from the face the
 * robot works from), y = -z_W x n, z down; place, approach (+a0 u - a1 n
 * + a2 z) and depart (-d n); the depart nearer the track than the place
 * (toward the robot, wherever the wall stands). */
static void check_lay(const zk_job_t *j, int k, const double n[3])
{
    zk_request_t *r = calloc(1, sizeof *r);
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_job_request(j, &M, k, NULL, 1, r, msg, sizeof msg), 0);
    const zk_job_cycle_t *c = &j->cycles[k - 1];
    const zk_job_wall_t *w = &j->walls[c->wall];
    const zk_pose_t *ap = &r->poses[r->n_poses - 3], *pl = &r->poses[r->n_poses - 2], *dp = &r->poses[r->n_poses - 1];
    double R[3][3], y[3] = {n[1], -n[0], 0};
    rot(pl->q, R);
    for (int i = 0; i < 3; i++) {
        zk_assert_near(w->n[i], n[i], 1e-15, "cycle %d: n[%d]", k, i);
        zk_assert_near(R[i][0], n[i], 1e-15, "cycle %d: tool0 x = n, component %d", k, i);
        zk_assert_near(R[i][1], y[i], 1e-15, "cycle %d: tool0 y = -z_W x n, component %d", k, i);
        zk_assert_near(R[i][2], i == 2 ? -1 : 0, 1e-15, "cycle %d: tool0 z down, component %d", k, i);
    }
    double want[3] = {w->start[0] + c->c * w->u[0], w->start[1] + c->c * w->u[1], 0.25 * c->row + 0.05};
    for (int i = 0; i < 3; i++) {
        zk_assert_near(pl->p[i], want[i], 1e-12, "cycle %d: place %d", k, i);
        zk_assert_near(ap->p[i], want[i] + 0.35 * w->u[i] - 0.35 * n[i] + (i == 2 ? 0.2 : 0), 1e-12, "approach %d", i);
        zk_assert_near(dp->p[i], want[i] - 0.35 * n[i], 1e-12, "cycle %d: depart %d", k, i);
    }
    /* toward the robot: the depart nearer the carriage's path than the place */
    double d[2];
    for (int e = 0; e < 2; e++) {
        const double *p = e ? dp->p : pl->p;
        double x = fmin(fmax(p[0], M.joint[0].min), M.joint[0].max);
        d[e] = hypot(p[0] - x, p[1]);
    }
    if (!(d[1] < d[0])) fail_msg("cycle %d: depart %g from the track, place %g", k, d[1], d[0]);
    assert_memory_equal(ap->q, pl->q, sizeof pl->q);
    assert_memory_equal(dp->q, pl->q, sizeof pl->q);
    assert_int_equal(zk_request_validate(r, &M, msg, sizeof msg), ZK_OK);
    free(r);
}

/* SPEC 11.4: walls in any direction and on either side: at 180 deg on the
 * +y side (worked from its left face: n = +y, section 8's orientation), on
 * the -y side along +x (left face, n = -y), end walls beyond the track's
 * ends at -90 and 90 deg (their `face`, n = +x and -x), crossing the axis
 * line; each plans, checks in reach and passes the strip. */
static void test_any_direction(void **st)
{
    (void)st;
    static const struct {
        const char *wall;
        double n[3];
        int face;
    } cases[] = {
        {"{\"start\": [2.0, 2.0], \"direction_deg\": 180, \"pairs\": 8, \"rows\": 2}", {0, 1, 0}, -1},
        {"{\"start\": [-2.0, -2.5], \"direction_deg\": 0, \"pairs\": 8, \"rows\": 2}", {0, -1, 0}, -1},
        {"{\"start\": [2.45, 1.0], \"direction_deg\": -90, \"face\": \"right\", \"pairs\": 4, \"rows\": 2}", {1, 0, 0}, 1},
        {"{\"start\": [-2.3, -1.0], \"direction_deg\": 90, \"face\": \"right\", \"pairs\": 4, \"rows\": 2}", {-1, 0, 0}, 1},
        {"{\"start\": [-2.3, 1.0], \"direction_deg\": -90, \"face\": \"left\", \"pairs\": 4, \"rows\": 2}", {-1, 0, 0}, -1},
    };
    zk_job_t j, s8;
    char msg[ZK_MSG_MAX];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (parse(cases[i].wall, "{}", "", &j, msg, sizeof msg)) fail_msg("case %zu: %s", i, msg);
        assert_int_equal(j.walls[0].face, cases[i].face);
        for (int k = 1; k <= j.n_cycles; k++) check_lay(&j, k, cases[i].n);
        assert_int_equal(zk_job_check(&j, &M, NULL), 0);
        zk_job_free(&j);
    }
    /* the wall at 180 deg is section 8's wall laid the other way: the same
     * place orientation (up to the quaternion's sign), the pairs mirrored */
    assert_int_equal(parse(cases[0].wall, "{}", "", &j, msg, sizeof msg), 0);
    assert_int_equal(zk_job_section8(&s8, msg, sizeof msg), 0);
    double Ra[3][3], Rb[3][3];
    rot(j.walls[0].q_place, Ra);
    rot(s8.walls[0].q_place, Rb);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) zk_assert_near(Ra[a][b], Rb[a][b], 1e-15, "R[%d][%d]", a, b);
    zk_assert_near(j.cycles[0].place[0], 1.75, 1e-15, "the first pair from x = 2 toward -x");
    zk_job_free(&s8);
    zk_job_free(&j);
}

/* SPEC 11.4: a wall whose footprint crosses the track's strip (the
 * carriage's path x in [min, max], |y| <= 0.5 m) is refused by name, before
 * any pose is checked; beside it or beyond the track's ends it is not. */
static char *check_text(zk_job_t *j, int *fails)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    *fails = zk_job_check(j, &M, f);
    fclose(f);
    return buf;
}

static void test_strip(void **st)
{
    (void)st;
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    int fails;
    assert_int_equal(parse("{\"rows\": 2}, {\"start\": [-0.5, -1.0], \"direction_deg\": 90, \"face\": \"right\", "
                           "\"pairs\": 4, \"rows\": 1}",
                           P2, "", &j, msg, sizeof msg), 0);
    char *out = check_text(&j, &fails);
    assert_int_equal(fails, 1);
    assert_string_equal(out, "walls[1]: its footprint (from (-0.5000, -1.0000) to (-0.5000, 1.0000), 0.3 m deep) crosses "
                             "the track's strip (the carriage's path: x in [-1.1320, 1.2030], |y| <= 0.5 m); move the "
                             "wall off it (beyond the track's ends a wall may cross the axis)\n");
    free(out);
    zk_job_free(&j);
    /* along the track: its near face at y = 0.45 crosses, at 0.5 touches */
    static const struct {
        const char *wall;
        int fails;
    } cases[] = {
        {"{\"start\": [-2.0, 0.6], \"rows\": 1}", 1},
        {"{\"start\": [-2.0, 0.65], \"rows\": 1}", 0},
        {"{\"start\": [-2.0, -0.6], \"rows\": 1}", 1},
        /* the carriage's path ends at the track's max, 1.203 */
        {"{\"start\": [1.35, 1.0], \"direction_deg\": -90, \"face\": \"right\", \"pairs\": 4, \"rows\": 1}", 1},
        {"{\"start\": [1.36, 1.0], \"direction_deg\": -90, \"face\": \"right\", \"pairs\": 4, \"rows\": 1}", 0},
        /* along the axis beyond the end; the even rows' shift counts (0.25
         * toward the track: x from 1.65 down to 1.15 in row 2) */
        {"{\"start\": [1.9, 0.0], \"direction_deg\": 180, \"face\": \"left\", \"pairs\": 1, \"rows\": 1, "
         "\"even_row_shift\": 0.25}", 0},
        {"{\"start\": [1.9, 0.0], \"direction_deg\": 180, \"face\": \"left\", \"pairs\": 1, \"rows\": 2, "
         "\"even_row_shift\": 0.25}", 1},
        /* an end wall across the axis beyond either end */
        {"{\"start\": [1.4, 1.0], \"direction_deg\": -90, \"face\": \"right\", \"pairs\": 4, \"rows\": 1}", 0},
        {"{\"start\": [-1.3, 1.0], \"direction_deg\": -90, \"face\": \"left\", \"pairs\": 4, \"rows\": 1}", 0},
        {"{\"start\": [-1.2, 1.0], \"direction_deg\": -90, \"face\": \"left\", \"pairs\": 4, \"rows\": 1}", 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (parse(cases[i].wall, "{}", "", &j, msg, sizeof msg)) fail_msg("case %zu: %s", i, msg);
        out = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&out, &len);
        int n = zk_job_check_layout(&j, &M, f, NULL);
        fclose(f);
        if (n != cases[i].fails) fail_msg("case %zu: %d failures, want %d: %s", i, n, cases[i].fails, out);
        if (n) assert_non_null(strstr(out, "walls[0]: its footprint"));
        free(out);
        zk_job_free(&j);
    }
    /* `zk wall --obstacles` on a job without them: its base 0 is refused by
     * the check, naming the key, before any cycle's boxes are made */
    assert_int_equal(parse("{\"rows\": 1}", "{\"base\": 0}", ", \"request\": {\"obstacles\": false}", &j, msg, sizeof msg),
                     0);
    assert_int_equal(zk_job_check(&j, &M, NULL), 0);
    j.obstacles = 1;
    out = check_text(&j, &fails);
    assert_int_equal(fails, 1);
    assert_string_equal(out, "pallets[0].base: 0 m must be >= 0.001 m (1 mm) with obstacles on: the pallet's base is an "
                             "obstacle box\n");
    free(out);
    zk_job_free(&j);
}

/* SPEC 11.4, 11.5: the check's failures by kind (a wall across the strip,
 * a job value, reach), each said as what it is; the baseline chain's cycles
 * without a feasible path counted by reason (B of reference 11.5: a wall
 * perpendicular to the track on its right: collisions, points without IK,
 * starts without IK), with obstacles and without. */
static void test_check_kinds(void **st)
{
    (void)st;
    zk_job_t j;
    char msg[ZK_MSG_MAX], what[400];
    zk_job_check_sum_t s;
    static const struct {
        const char *walls, *pallets, *extra, *what;
        int values, strip, reach;
    } cases[] = {
        {"{\"start\": [-2, 0.6499], \"rows\": 1}", P2, "", "1 wall crosses the track's strip", 0, 1, 0},
        {"{\"rows\": 1}", "{\"base\": 0}, {\"centre_x\": -0.7}", ", \"request\": {\"obstacles\": false}",
         "1 job value refused", 1, 0, 0},
        {"{\"rows\": 1}", P2, ", \"request\": {\"extaxis_bounds\": [-100, 100]}", "1 job value refused", 1, 0, 0},
        {"{\"start\": [-2.0, 3.6], \"rows\": 1, \"pairs\": 2}", P2, "", "6 poses or groups out of reach", 0, 0, 6},
        {"{\"start\": [-2.0, 2.0], \"pairs\": 6, \"rows\": 1}, {\"start\": [-0.5, 1.0], \"direction_deg\": 90, "
         "\"face\": \"left\", \"pairs\": 3, \"rows\": 1}", P2, "", "1 pair of walls laid through each other", 0, 0, 0},
        {"{\"start\": [0.0, -1.5], \"pairs\": 2, \"rows\": 1}", P2, "", "1 wall on a pallet or the nozzle's stand", 0, 0, 0},
        {"{\"rows\": 1}", P2, "", "", 0, 0, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        if (parse(cases[i].walls, cases[i].pallets, cases[i].extra, &j, msg, sizeof msg))
            fail_msg("case %zu: %s", i, msg);
        j.obstacles = 1; /* as zk job check --obstacles */
        int n = zk_job_check_sum(&j, &M, NULL, &s);
        zk_job_check_what(&s, what, sizeof what);
        if (s.values != cases[i].values || s.strip != cases[i].strip || s.reach != cases[i].reach ||
            s.other || s.overflow || n != s.values + s.strip + s.cross + s.stand + s.reach || strcmp(what, cases[i].what))
            fail_msg("case %zu: %d values, %d strip, %d reach, %d other: '%s'", i, s.values, s.strip, s.reach,
                     s.other, what);
        zk_job_free(&j);
    }
    /* (the pallets off the wall's footprint: on it, the layout is refused) */
    assert_int_equal(parse("{\"start\": [1, -1], \"direction_deg\": -90, \"pairs\": 2, \"face\": \"left\"}",
                           "{\"centre_x\": -0.7}, {\"centre_x\": -1.9}", "", &j, msg, sizeof msg), 0);
    zk_job_base_sum_t b;
    assert_int_equal(zk_job_check(&j, &M, NULL), 0); /* every pose is in reach ... */
    assert_int_equal(zk_job_check_baseline(&j, &M, NULL, &b), 20); /* ... but no baseline cycle is feasible */
    assert_int_equal(b.collide, 1);
    assert_int_equal(b.no_ik, 15);
    assert_int_equal(b.unprepared, 4);
    assert_true(fabs(b.least + 0.051) < 5e-5);
    zk_job_baseline_what(&j, &b, what, sizeof what);
    assert_string_equal(what, "20 of 20 baseline cycles without a feasible path: 1 collides (clearance at or below "
                              "request.clearance_margin 0 m, SPEC 10.3), 15 with path points without an admissible IK "
                              "solution, 4 whose request cannot be prepared");
    zk_job_free(&j); /* (without obstacles: 16 without IK, 4 not prepared; check_job.sh, natively) */
    /* a feasible chain, without obstacles: said so */
    assert_int_equal(parse("{\"rows\": 2}", P2, ", \"request\": {\"obstacles\": false}", &j, msg, sizeof msg), 0);
    assert_int_equal(zk_job_check_baseline(&j, &M, NULL, &b), 0);
    zk_job_baseline_what(&j, &b, what, sizeof what);
    assert_string_equal(what, "every baseline cycle has a feasible path (no obstacles)");
    zk_job_free(&j);
}

/* SPEC 11.4: a "+y" pallet is the mirror image of a "-y" one across the
 * track axis: every pick and extra pose at (x, -y, z) with the mirrored
 * orientation (tool0 x = +y_W), its base and stacks mirrored, the rest of
 * each request the same, bit for bit. */
static void test_pallet_side(void **st)
{
    (void)st;
    zk_job_t a, b;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{\"rows\": 4}", "{\"depth_rows\": 3}, {\"centre_x\": -0.7, \"layers\": 3}", "", &a, msg,
                           sizeof msg), 0);
    assert_int_equal(parse("{\"rows\": 4}",
                           "{\"depth_rows\": 3, \"side\": \"+y\", \"near_edge_y\": 1.0}, "
                           "{\"centre_x\": -0.7, \"layers\": 3, \"side\": \"+y\", \"near_edge_y\": 1.0}",
                           "", &b, msg, sizeof msg), 0);
    assert_int_equal(a.n_cycles, 32);
    assert_int_equal(b.n_cycles, 32);
    zk_request_t *ra = calloc(1, sizeof *ra), *rb = calloc(1, sizeof *rb);
    for (int k = 1; k <= a.n_cycles; k++) {
        assert_int_equal(zk_job_request(&a, &M, k, NULL, 1, ra, msg, sizeof msg), 0);
        assert_int_equal(zk_job_request(&b, &M, k, NULL, 1, rb, msg, sizeof msg), 0);
        assert_int_equal(ra->n_poses, rb->n_poses);
        int npick = ra->group_sizes[0];
        for (int i = 0; i < ra->n_poses; i++) {
            const zk_pose_t *p = &ra->poses[i], *q = &rb->poses[i];
            int mirrored = i >= 1 && i <= npick + a.cycles[k - 1].n_extra; /* pick and extra groups */
            assert_true(q->p[0] == p->p[0] && q->p[2] == p->p[2]);
            assert_true(q->p[1] == (mirrored ? -p->p[1] : p->p[1]));
            double Ra[3][3], Rb[3][3];
            rot(p->q, Ra);
            rot(q->q, Rb);
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) /* M R M, M = diag(1, -1, 1) */
                    zk_assert_near(Rb[r][c], mirrored && (r == 1) != (c == 1) ? -Ra[r][c] : Ra[r][c], 1e-15,
                                   "cycle %d pose %d R[%d][%d]", k, i, r, c);
            if (mirrored) zk_assert_near(Rb[1][0], 1, 1e-15, "cycle %d pose %d: tool0 x = +y_W", k, i);
        }
        assert_int_equal(ra->n_obstacles, rb->n_obstacles);
        int runs = (k - 1) / 8 + ((k - 1) % 8 != 0); /* one wall of 8 pairs: a run per row begun */
        for (int o = 0; o < ra->n_obstacles; o++) {
            const zk_obstacle_t *p = &ra->obstacles[o], *q = &rb->obstacles[o];
            int same = o < runs || o == ra->n_obstacles - 1; /* the wall's runs, the nozzle stand */
            assert_true(q->c[0] == p->c[0] && q->c[2] == p->c[2]);
            assert_true(q->c[1] == (same ? p->c[1] : -p->c[1]));
            assert_memory_equal(q->q, p->q, sizeof p->q);
            assert_memory_equal(q->h, p->h, sizeof p->h);
        }
    }
    /* the first pallet's base: y from 1.0 to 1.9 */
    zk_obstacle_t ob[ZK_MAX_OBSTACLES];
    zk_job_obstacles(&b, 1, ob, ZK_MAX_OBSTACLES);
    zk_assert_near(ob[0].c[1] - ob[0].h[1], 1.0, 1e-15, "the +y base's near edge");
    zk_assert_near(ob[0].c[1] + ob[0].h[1], 1.9, 1e-15, "its far edge");
    free(ra);
    free(rb);
    zk_job_free(&a);
    zk_job_free(&b);
    /* extra groups pass the pallets on the picked pallet's side only */
    assert_int_equal(parse("{\"rows\": 2}",
                           "{\"centre_x\": -1.2, \"side\": \"+y\", \"near_edge_y\": 1}, {\"centre_x\": 0}, "
                           "{\"centre_x\": 0.9, \"side\": \"+y\", \"near_edge_y\": 1}",
                           "", &a, msg, sizeof msg), 0);
    assert_int_equal(a.cycles[0].n_extra, 1);
    ra = calloc(1, sizeof *ra);
    assert_int_equal(zk_job_request(&a, &M, 1, NULL, 0, ra, msg, sizeof msg), 0);
    assert_true(ra->poses[4].p[0] == 0.9 + 0.6 && ra->poses[4].p[1] == 1.0);
    free(ra);
    zk_job_free(&a);
}

/* The L-shaped job: a window, a second wall at -60 deg, two unequal
 * pallets, obstacles on: its plan here, every pose in reach in
 * tests/check_job.sh (natively: the check of 36 cycles is slow under
 * valgrind); the -60 deg wall's lay poses. */
static void test_l_shaped(void **st)
{
    (void)st;
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    assert_int_equal(parse("{\"start\": [-2.0, 2.0], \"pairs\": 5, \"rows\": 6, \"openings\": [[0.75, 1.75, 0.5, 1.0]]}, "
                           "{\"start\": [0.7, 2.0], \"direction_deg\": -60, \"pairs\": 2, \"rows\": 6}",
                           "{\"centre_x\": 0.6, \"depth_rows\": 3, \"layers\": 6}, "
                           "{\"centre_x\": -0.8, \"depth_rows\": 2, \"layers\": 4}",
                           "", &j, msg, sizeof msg), 0);
    assert_int_equal(j.obstacles, 1);
    assert_int_equal(j.n_cycles, 36);
    assert_int_equal(j.n_skipped, 6);
    assert_int_equal(j.walls[1].face, 1); /* toward the axis: its right, n = z_W x u */
    double a = -60 * M_PI / 180, n[3] = {-sin(a), cos(a), 0};
    check_lay(&j, 6, n); /* row 1, wall 1, pair 0 */
    assert_int_equal(j.cycles[5].wall, 1);
    assert_int_equal(zk_job_check_layout(&j, &M, NULL, NULL), 0);
    zk_job_free(&j);
}

/* SPEC 12.3: a job names its model: a file relative to the job file (a
 * path or a bare name next to it), else a shipped model's name; what is
 * neither is refused naming the key. */
static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_model_key(void **st)
{
    (void)st;
    char dir[] = "/tmp/zk_job_model_XXXXXX", path[512], want[1024], msg[ZK_MSG_MAX];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/arm.model", dir);
    write_text(path, "format = zednik-model-1\n");
    static const char *const names[] = {"arm.model", "./arm.model"};
    zk_job_t j;
    for (int k = 0; k < 2; k++) {
        char job[512], text[512];
        snprintf(job, sizeof job, "%s/job%d.json", dir, k);
        snprintf(text, sizeof text, "{\"format\": \"zednik-job-1\", \"walls\": [{}], \"pallets\": [{}, {}], "
                 "\"model\": \"%s\"}", names[k]);
        write_text(job, text);
        if (zk_job_load(job, &j, msg, sizeof msg)) fail_msg("%s", msg);
        assert_string_equal(j.model, names[k]);
        snprintf(want, sizeof want, "%s/%s", dir, names[k]);
        assert_string_equal(j.model_path, want);
        zk_job_free(&j);
    }
    /* a path that is no file, a bare name that is neither */
    char job[512];
    snprintf(job, sizeof job, "%s/bad.json", dir);
    write_text(job, "{\"format\": \"zednik-job-1\", \"walls\": [{}], \"pallets\": [{}, {}], \"model\": \"sub/x.model\"}");
    assert_int_equal(zk_job_load(job, &j, msg, sizeof msg), -1);
    snprintf(want, sizeof want, "%s: model: cannot open %s/sub/x.model (a path relative to the job file)", job, dir);
    assert_string_equal(msg, want);
    write_text(job, "{\"format\": \"zednik-job-1\", \"walls\": [{}], \"pallets\": [{}, {}], \"model\": \"no-such-arm\"}");
    assert_int_equal(zk_job_load(job, &j, msg, sizeof msg), -1);
    snprintf(want, sizeof want, "%s: model: 'no-such-arm' is no file next to the job nor a shipped model (looked in ",
             job);
    assert_int_equal(strncmp(msg, want, strlen(want)), 0);
    /* a job without the key names none; the section-8 job neither */
    assert_int_equal(zk_job_section8(&j, msg, sizeof msg), 0);
    assert_string_equal(j.model_path, "");
    zk_job_free(&j);
    snprintf(path, sizeof path, "rm -rf %s", dir);
    assert_int_equal(system(path), 0);
}

/* SPEC 12.3: job coordinates are in the track's frame. The section-8 job
 * on a track shifted by (0.5, 0, 0) or turned by 90 deg about z_W: every
 * pose and obstacle moves (turns) with the track, and every group's
 * interval stays where it was on the track. */
static void check_moved(const zk_model_t *T, double dx, int turn)
{
    zk_job_t j;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_job_section8(&j, msg, sizeof msg), 0);
    zk_request_t *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    const double c = 0.7071067811865476;
    for (int k = 1; k <= j.n_cycles; k++) {
        assert_int_equal(zk_job_request(&j, &M, k, NULL, 1, a, msg, sizeof msg), 0);
        assert_int_equal(zk_job_request(&j, T, k, NULL, 1, b, msg, sizeof msg), 0);
        assert_int_equal(a->n_poses, b->n_poses);
        for (int i = 1; i < a->n_poses; i++) { /* pose 0: the start, FK at q = 0 */
            const double *p = a->poses[i].p, *q = a->poses[i].q;
            double wp[3] = {p[0] + dx, p[1], p[2]}, wq[4] = {q[0], q[1], q[2], q[3]};
            if (turn) {
                wp[0] = -p[1]; wp[1] = p[0];
                wq[0] = c * (q[0] - q[3]); wq[1] = c * (q[1] - q[2]);
                wq[2] = c * (q[2] + q[1]); wq[3] = c * (q[3] + q[0]);
            }
            for (int e = 0; e < 3; e++) zk_assert_near(b->poses[i].p[e], wp[e], 1e-15, "cycle %d pose %d", k, i);
            for (int e = 0; e < 4; e++) zk_assert_near(b->poses[i].q[e], wq[e], 1e-15, "cycle %d pose %d", k, i);
        }
        assert_int_equal(a->n_obstacles, b->n_obstacles);
        for (int o = 0; o < a->n_obstacles; o++) {
            const double *p = a->obstacles[o].c;
            double w[3] = {turn ? -p[1] : p[0] + dx, turn ? p[0] : p[1], p[2]};
            for (int e = 0; e < 3; e++) zk_assert_near(b->obstacles[o].c[e], w[e], 1e-15, "cycle %d box %d", k, o);
            for (int e = 0; e < 3; e++) assert_true(b->obstacles[o].h[e] == a->obstacles[o].h[e]);
        }
        zk_interval_t ia[ZK_MAX_GROUPS], ib[ZK_MAX_GROUPS];
        assert_int_equal(zk_intervals(&M, a, ia, msg, sizeof msg), ZK_OK);
        assert_int_equal(zk_intervals(T, b, ib, msg, sizeof msg), ZK_OK);
        for (int g = 0; g < a->n_groups; g++) {
            zk_assert_near(ib[g].lo, ia[g].lo, 1e-12, "cycle %d group %d", k, g);
            zk_assert_near(ib[g].hi, ia[g].hi, 1e-12, "cycle %d group %d", k, g);
        }
    }
    free(a);
    free(b);
    zk_job_free(&j);
}

static void test_track_frame(void **st)
{
    (void)st;
    zk_model_t T;
    zk_model_nominal(&T);
    T.world_base.p[0] += 0.5;
    assert_int_equal(zk_model_validate(&T, NULL, 0), ZK_OK);
    check_moved(&T, 0.5, 0);
    zk_model_nominal(&T);
    const double Rz[3][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
    double R[3][3];
    zk_rot_mul(Rz, T.world_base.R, R);
    memcpy(T.world_base.R, R, sizeof R);
    assert_int_equal(zk_model_validate(&T, NULL, 0), ZK_OK);
    check_moved(&T, 0, 1);
    /* the nominal track is the job's frame itself: the same doubles */
    zk_job_frame_t f;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_job_frame(&M, &f, msg, sizeof msg), 0);
    assert_true(f.identity);
}

/* The name of pose pi of cycle k's labels. */
static const char *pose_name(const zk_job_t *j, int k, int pi, char *buf, size_t cap)
{
    zk_job_pose_label_t lab[ZK_MAX_POSES];
    assert_true(pi < zk_job_pose_labels(j, k, lab));
    zk_job_pose_name(&lab[pi], buf, cap);
    return buf;
}

/* The generator's pose labels (zk_job_pose_labels) on jobs/house.json:
 * index for index with the request's poses, each agreeing with where its
 * pose is (the pair from its wall, row and pair, the pallet pair from its
 * pallet, layer, depth row and side, an extra group's helper from its
 * pallet) and with the plan; chosen poses by their known names. */
static void test_pose_labels(void **st)
{
    (void)st;
    zk_job_t j;
    char msg[ZK_MSG_MAX], name[160];
    assert_int_equal(load("jobs/house.json", &j), 60);
    zk_request_t *r = malloc(sizeof *r);
    assert_non_null(r);
    double L = j.brick[0], D = j.brick[1], H = j.brick[2], prev[ZK_NJ] = {0};
    int extras = 0;
    for (int k = 1; k <= j.n_cycles; k++) {
        const zk_job_cycle_t *c = &j.cycles[k - 1];
        assert_int_equal(zk_job_request(&j, &M, k, prev, 1, r, msg, sizeof msg), 0);
        zk_job_pose_label_t lab[ZK_MAX_POSES];
        assert_int_equal(zk_job_pose_labels(&j, k, lab), r->n_poses);
        assert_int_equal(lab[0].kind, ZK_JOB_POSE_START);
        assert_int_equal(lab[0].wall, k == 1 ? -1 : c[-1].wall); /* chained: the previous cycle's depart */
        for (int pi = 1; pi < r->n_poses; pi++) {
            const zk_job_pose_label_t *l = &lab[pi];
            const double *p = r->poses[pi].p; /* the nominal track: the job's frame is W */
            if (l->kind >= ZK_JOB_POSE_LAY_APPROACH) {
                assert_int_equal(l->wall, c->wall), assert_int_equal(l->row, c->row);
                assert_int_equal(l->pair, c->pair);
            }
            if (l->kind == ZK_JOB_POSE_PLACE) {
                const zk_job_wall_t *w = &j.walls[l->wall];
                double u = L + 2 * L * l->pair + (l->row % 2 ? 0.0 : w->even_row_shift);
                zk_assert_near(p[0], w->start[0] + u * w->u[0], 1e-12, "cycle %d place x", k);
                zk_assert_near(p[1], w->start[1] + u * w->u[1], 1e-12, "cycle %d place y", k);
                zk_assert_near(p[2], H * l->row + j.flange_above_top, 1e-12, "cycle %d place z", k);
            } else if (l->kind == ZK_JOB_POSE_PICK) {
                const zk_job_pallet_t *q = &j.pallets[l->pallet];
                assert_int_equal(l->pallet, c->pallet);
                zk_assert_near(p[0], q->centre_x + (l->side ? -L : L), 1e-12, "cycle %d pick x", k);
                zk_assert_near(p[1], q->near_edge_y - D / 2 - D * (l->depth - 1), 1e-12, "cycle %d pick y", k);
                zk_assert_near(p[2], q->base + H * l->layer + j.flange_above_top, 1e-12, "cycle %d pick z", k);
            } else if (l->kind == ZK_JOB_POSE_EXTRA) {
                zk_assert_near(p[0], j.pallets[l->pallet].centre_x + j.helper_dx, 1e-12, "cycle %d extra", k);
                assert_true(l->pallet != c->pallet);
                extras++;
            }
        }
        memcpy(prev, r->poses[0].p, sizeof prev); /* any chained start */
    }
    assert_int_equal(extras, 20); /* pallets[1]'s 20 cycles pass pallets[0] */
    /* known poses: cycle 1 lays walls[0]'s first pair from pallets[0]'s top
     * layer, nearest depth row, right pair; cycle 2 its left pair; cycle 41
     * (pallets[0]'s 40 pairs gone) takes pallets[1]'s first, passing
     * pallets[0]'s right depart helper (an extra group) */
    assert_string_equal(pose_name(&j, 1, 1, name, sizeof name), "pallets[0] approach helper");
    assert_string_equal(pose_name(&j, 1, 2, name, sizeof name), "pallets[0] layer 5 depth row 1 right pair");
    assert_string_equal(pose_name(&j, 1, 3, name, sizeof name), "pallets[0] right depart helper");
    assert_string_equal(pose_name(&j, 1, 4, name, sizeof name), "nozzle before");
    assert_string_equal(pose_name(&j, 1, 5, name, sizeof name), "nozzle behind");
    assert_string_equal(pose_name(&j, 1, 8, name, sizeof name), "nozzle depart (walls[0] orientation)");
    assert_string_equal(pose_name(&j, 1, 10, name, sizeof name), "walls[0] row 1 pair 0 place");
    assert_string_equal(pose_name(&j, 2, 2, name, sizeof name), "pallets[0] layer 5 depth row 1 left pair");
    assert_string_equal(pose_name(&j, 2, 3, name, sizeof name), "pallets[0] left depart helper");
    assert_string_equal(pose_name(&j, 2, 4, name, sizeof name), "pallets[0] right depart helper");
    assert_string_equal(pose_name(&j, 2, 0, name, sizeof name), "the start (walls[0] row 1 pair 0 depart)");
    assert_string_equal(pose_name(&j, 3, 2, name, sizeof name), "pallets[0] layer 4 depth row 1 right pair");
    assert_string_equal(pose_name(&j, 4, 11, name, sizeof name), "walls[0] row 1 pair 5 place"); /* 3, 4: the opening */
    assert_string_equal(pose_name(&j, 41, 2, name, sizeof name), "pallets[1] layer 5 depth row 1 right pair");
    assert_string_equal(pose_name(&j, 41, 4, name, sizeof name), "pallets[0] right depart helper (extra group)");
    assert_string_equal(pose_name(&j, 1, 0, name, sizeof name), "the start (q = 0)");
    assert_int_equal(zk_job_pose_labels(&j, 61, NULL), -1);
    free(r);
    zk_job_free(&j);
}

/* On a turned track the poses are in W, their labels the job's: an extra
 * group's helper names the pallet it passes (the check once looked it up
 * by its W x coordinate, and named the list's last pallet). */
static void test_pose_labels_frame(void **st)
{
    (void)st;
    zk_model_t T;
    zk_model_nominal(&T);
    const double Rz[3][3] = {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
    double R[3][3];
    zk_rot_mul(Rz, T.world_base.R, R);
    memcpy(T.world_base.R, R, sizeof R);
    assert_int_equal(zk_model_validate(&T, NULL, 0), ZK_OK);
    zk_job_t j;
    char msg[ZK_MSG_MAX], name[160];
    assert_int_equal(parse("{\"pairs\": 2, \"rows\": 1}",
                           "{\"centre_x\": -1.5}, {\"centre_x\": 1.2}, {\"centre_x\": 0.0}, "
                           "{\"centre_x\": 0.0, \"near_edge_y\": 1.0, \"side\": \"+y\"}",
                           "", &j, msg, sizeof msg), 0);
    zk_request_t *r = malloc(sizeof *r);
    assert_non_null(r);
    assert_int_equal(zk_job_request(&j, &T, 1, NULL, 0, r, msg, sizeof msg), 0);
    zk_job_pose_label_t lab[ZK_MAX_POSES];
    assert_int_equal(zk_job_pose_labels(&j, 1, lab), r->n_poses);
    zk_job_frame_t f;
    assert_int_equal(zk_job_frame(&T, &f, msg, sizeof msg), 0);
    int want[2] = {2, 1}, n = 0; /* toward the nozzle: pallets[2] (x 0), then pallets[1] (x 1.2) */
    for (int pi = 1; pi < r->n_poses; pi++) {
        if (lab[pi].kind != ZK_JOB_POSE_EXTRA) continue;
        assert_true(n < 2);
        assert_int_equal(lab[pi].pallet, want[n++]);
        double jp[3];
        zk_job_frame_point_inv(&f, r->poses[pi].p, jp);
        zk_assert_near(jp[0], j.pallets[lab[pi].pallet].centre_x + j.helper_dx, 1e-12, "pose %d", pi);
        zk_job_pose_name(&lab[pi], name, sizeof name);
        char want_name[64];
        snprintf(want_name, sizeof want_name, "pallets[%d] right depart helper (extra group)", lab[pi].pallet);
        assert_string_equal(name, want_name);
    }
    assert_int_equal(n, 2);
    assert_int_equal(j.cycles[0].n_extra, 2); /* the plan counts the same extras */
    free(r);
    zk_job_free(&j);
}

int main(void)
{
    zk_model_nominal(&M);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_errors),          cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_door_window),     cmocka_unit_test(test_small_wall_openings),
        cmocka_unit_test(test_staircase_2x4),   cmocka_unit_test(test_corner),
        cmocka_unit_test(test_check),          cmocka_unit_test(test_too_many_obstacles),
        cmocka_unit_test(test_check_counts_obstacles), cmocka_unit_test(test_check_bounds_beyond_limits),
        cmocka_unit_test(test_obstacle_labels),
        cmocka_unit_test(test_model_key),       cmocka_unit_test(test_track_frame),
        cmocka_unit_test(test_any_direction),   cmocka_unit_test(test_strip),
        cmocka_unit_test(test_pallet_side),     cmocka_unit_test(test_l_shaped),
        cmocka_unit_test(test_check_kinds),
        cmocka_unit_test(test_pose_labels),     cmocka_unit_test(test_pose_labels_frame),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
