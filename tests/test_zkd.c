/* tests/test_zkd.c - zkd's request handling (tools/zkd/serve.c) in-process
 * over LCM's memq:// (no network, no root): a valid request gets the same
 * answer as zk_optimize, an invalid one an error naming the field on its
 * reply_channel, malformed packets are counted and dropped, n_groups = 0
 * is answered without the generated decoder, a repeated id gets the cached
 * bytes, the heartbeat's counters, the stop signal (best point, status
 * budget, "stopped by SIGTERM"), heartbeats during a long request, and
 * error answers with NaN numbers (null in zk send's JSON), obstacles
 * (the same answer; more than 64 refused by the layout check), the model's
 * reload (a good file swaps model, hash and answers and clears the cache; a
 * bad one keeps all; counters stay), the heartbeat's version and the
 * watchdog's beat from the loop and during a long request, zk status's
 * decoder of heartbeat packets (cut, unterminated, forged), the
 * client's layout check of responses, and the receive side: the largest
 * request's size, a packet longer than that never kept, a full queue's
 * drops counted and logged while the queued requests are answered. The namespace
 * tests over UDP multicast are tests/check_lcm.sh and check_service.sh. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "common/io.h"
#include "common/json_io.h"
#include "common/model_io.h"
#include "zkd/serve.h"

typedef struct got_t {
    int n;                      /* responses seen */
    zednik_optimize_response_t last;
    int have_last;
    unsigned char raw[1 << 16]; /* the last response's bytes */
    int raw_len;
    int n_status;
    zednik_status_t status;
    int have_status;
} got_t;

static lcm_t *L;
static zk_serve_t *S;
static got_t G, GR; /* ZK_OPTIMIZE_RESPONSE, MY_REPLIES */
static volatile sig_atomic_t STOP;
static zk_request_t REQ;
static char CFG[ZK_MAX_POSES][2];
static char *CFGP[ZK_MAX_POSES];

static void on_resp(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    got_t *g = user;
    if (g->have_last) zednik_optimize_response_t_decode_cleanup(&g->last);
    g->have_last = zednik_optimize_response_t_decode(rb->data, 0, (int)rb->data_size, &g->last) >= 0;
    assert_true(g->have_last);
    assert_true(rb->data_size <= sizeof g->raw);
    memcpy(g->raw, rb->data, rb->data_size);
    g->raw_len = (int)rb->data_size;
    g->n++;
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    got_t *g = user;
    if (g->have_status) zednik_status_t_decode_cleanup(&g->status);
    g->have_status = zednik_status_t_decode(rb->data, 0, (int)rb->data_size, &g->status) >= 0;
    g->n_status++;
}

/* Dispatches everything queued: LCM's messages (a request goes into zkd's
 * receive queue), then zkd's queue (its answers go out on LCM), until
 * neither has anything left. */
static void pump(void)
{
    int more;
    do {
        more = 0;
        while (lcm_handle_timeout(L, 20) > 0) more = 1;
        if (zk_serve_drain(S) > 0) more = 1;
    } while (more);
}

static void send_raw(const void *buf, int len)
{
    assert_int_equal(lcm_publish(L, ZK_CHANNEL_REQUEST, buf, (unsigned)len), 0);
    pump();
}

static int encode(const zk_request_t *r, int64_t id, const char *reply, unsigned char *buf, int cap)
{
    zednik_optimize_request_t m;
    zk_lcm_from_request(r, id, reply, &m, CFG, CFGP);
    int n = zednik_optimize_request_t_encode(buf, 0, cap, &m);
    assert_true(n > 0);
    return n;
}

static void send_req(const zk_request_t *r, int64_t id, const char *reply)
{
    static unsigned char buf[1 << 16];
    send_raw(buf, encode(r, id, reply, buf, sizeof buf));
}

static int setup(void **st)
{
    (void)st;
    zk_model_t m;
    zk_model_nominal(&m);
    char msg[256];
    size_t len;
    char *text = zk_read_file("tests/data/brick_cycle.json", &len, msg, sizeof msg);
    assert_non_null(text);
    assert_int_equal(zk_json_read_request(text, len, &m, &REQ, msg, sizeof msg), ZK_OK);
    free(text);
    memset(&G, 0, sizeof G);
    memset(&GR, 0, sizeof GR);
    L = lcm_create("memq://");
    assert_non_null(L);
    S = malloc(sizeof *S);
    assert_non_null(S);
    zk_serve_defaults(S);
    S->log = tmpfile();
    assert_non_null(S->log);
    S->level = ZK_LOG_DEBUG;
    STOP = 0;
    S->stop = &STOP;
    assert_int_equal(zk_serve_start(S, L), 0);
    lcm_subscribe(L, ZK_CHANNEL_RESPONSE, on_resp, &G);
    lcm_subscribe(L, "MY_REPLIES", on_resp, &GR);
    lcm_subscribe(L, ZK_CHANNEL_STATUS, on_status, &G);
    pump();
    return 0;
}

static int teardown(void **st)
{
    (void)st;
    zk_serve_end(S);
    fclose(S->log);
    free(S);
    lcm_destroy(L);
    if (G.have_last) zednik_optimize_response_t_decode_cleanup(&G.last);
    if (GR.have_last) zednik_optimize_response_t_decode_cleanup(&GR.last);
    if (G.have_status) zednik_status_t_decode_cleanup(&G.status);
    return 0;
}

/* The whole log so far, for the lines a request must leave. */
static const char *log_text(void)
{
    static char buf[1 << 20];
    fflush(S->log);
    long end = ftell(S->log);
    rewind(S->log);
    size_t n = fread(buf, 1, sizeof buf - 1, S->log);
    buf[n] = '\0';
    fseek(S->log, end, SEEK_SET);
    return buf;
}

static void test_valid_request(void **st)
{
    (void)st;
    send_req(&REQ, 11, "");
    assert_int_equal(G.n, 1);
    assert_true(G.last.request_id == 11);
    /* the same answer as the library in-process */
    zk_model_t m;
    zk_model_nominal(&m);
    zk_request_t r = REQ;
    static zk_workspace_t ws;
    static zk_response_t want;
    zk_optimize(&m, &r, &ws, &want);
    assert_true(want.status >= 0);
    assert_int_equal(G.last.status, want.status);
    assert_int_equal(G.last.fevals, want.fevals);
    assert_int_equal(G.last.n_groups, want.n_groups);
    for (int g = 0; g < want.n_groups; g++) assert_true(G.last.solutions[g] == want.solutions[g]);
    assert_true(G.last.loss == want.loss);
    assert_int_equal(G.last.n_path, want.n_path);
    /* the path's labels travel with it */
    for (int k = 0; k < want.n_path; k++) {
        assert_int_equal(G.last.path_group[k], want.path_group[k]);
        assert_int_equal(G.last.path_pose[k], want.path_pose[k]);
    }
    assert_int_equal(G.last.path_group[0], -1);
    assert_int_equal(G.last.path_pose[4], -1); /* group 1's first entry point */
    /* and back into the library's response */
    static zk_response_t back;
    assert_int_equal(zk_lcm_to_response(&G.last, &back), ZK_OK);
    assert_memory_equal(back.path_group, want.path_group, (size_t)want.n_path * sizeof want.path_group[0]);
    assert_memory_equal(back.path_pose, want.path_pose, (size_t)want.n_path * sizeof want.path_pose[0]);
    assert_int_equal(S->requests, 1);
    assert_int_equal(S->errors, 0);
    assert_non_null(strstr(log_text(), "request id=11 groups=3"));
}

static void test_invalid_request(void **st)
{
    (void)st;
    zk_request_t r = REQ;
    r.group_sizes[2] = 2; /* sizes no longer add up to the poses */
    send_req(&r, 12, "MY_REPLIES");
    assert_int_equal(G.n, 0);
    assert_int_equal(GR.n, 1);
    assert_true(GR.last.request_id == 12);
    assert_int_equal(GR.last.status, ZK_ESIZE);
    assert_string_equal(GR.last.status_name, "size");
    assert_non_null(strstr(GR.last.status_message, "group_sizes"));
    assert_int_equal(S->errors, 1);
    assert_non_null(strstr(log_text(), "request id=12"));
}

/* Error answers carry no numbers: loss and criteria NaN on the wire, null
 * in the JSON zk send prints (SPEC 6.2), for a validation error, an error
 * of the conversion and n_groups = 0 (answered before decoding). */
static void expect_null_numbers(void)
{
    assert_true(GR.have_last && GR.last.status < 0);
    assert_true(isnan(GR.last.loss));
    for (int j = 0; j < 5; j++) assert_true(isnan(GR.last.criteria[j]));
    assert_int_equal(GR.last.fevals, 0);
    assert_int_equal(GR.last.n_path, 0);
    static zk_response_t back;
    assert_int_equal(zk_lcm_to_response(&GR.last, &back), ZK_OK);
    char *json = zk_json_response(&back);
    assert_non_null(json);
    assert_non_null(strstr(json, "\"loss\":null,\"criteria\":[null,null,null,null,null],\"fevals\":0,"));
    assert_non_null(strstr(json, "\"joint_path\":[],\"path_labels\":[],\"clearance\":null,\"clearance_at\":null}"));
    free(json);
}

static void test_error_answers_null(void **st)
{
    (void)st;
    zk_request_t r = REQ;
    r.max_feval = 0; /* validation */
    send_req(&r, 51, "MY_REPLIES");
    assert_int_equal(GR.n, 1);
    assert_int_equal(GR.last.status, ZK_ERANGE);
    expect_null_numbers();
    r = REQ;
    r.n_config = r.n_poses; /* a configuration string the conversion refuses */
    memset(r.config, '-', (size_t)r.n_poses);
    r.config[3] = '\0';
    send_req(&r, 52, "MY_REPLIES");
    assert_int_equal(GR.n, 2);
    assert_int_equal(GR.last.status, ZK_EPARSE);
    assert_non_null(strstr(GR.last.status_message, "configuration[3]"));
    expect_null_numbers();
    r = REQ;
    r.n_groups = r.n_lin = 0; /* refused by the layout check */
    send_req(&r, 53, "MY_REPLIES");
    assert_int_equal(GR.n, 3);
    assert_int_equal(GR.last.status, ZK_ESIZE);
    expect_null_numbers();
}

static void test_malformed_dropped(void **st)
{
    (void)st;
    static unsigned char buf[1 << 16];
    int n = encode(&REQ, 13, "", buf, sizeof buf);
    send_raw(buf, n - 1);           /* truncated */
    send_raw("not a request", 13);  /* garbage */
    buf[0] ^= 1;                    /* wrong fingerprint */
    send_raw(buf, n);
    assert_int_equal(G.n, 0);
    /* dropped by the receive side: never queued */
    assert_int_equal(S->undecodable + S->rx_undecodable, 3);
    assert_int_equal(S->requests, 0);
    assert_non_null(strstr(log_text(), "undecodable packet (13 bytes)"));
    /* still serving */
    send_req(&REQ, 14, "");
    assert_int_equal(G.n, 1);
    assert_true(G.last.request_id == 14);
}

static void test_zero_groups(void **st)
{
    (void)st;
    zk_request_t r = REQ;
    r.n_groups = r.n_lin = 0; /* LCM 1.3.1's decoder: memcpy(NULL, buf, 0) */
    send_req(&r, 15, "MY_REPLIES");
    assert_int_equal(GR.n, 1);
    assert_true(GR.last.request_id == 15);
    assert_int_equal(GR.last.status, ZK_ESIZE);
    assert_string_equal(GR.last.status_message, "group_sizes: 0 groups; need at least one");
    assert_int_equal(S->errors, 1);
}

static void test_repeated_id_cached(void **st)
{
    (void)st;
    send_req(&REQ, 16, "");
    assert_int_equal(G.n, 1);
    unsigned char first[sizeof G.raw];
    int first_len = G.raw_len;
    memcpy(first, G.raw, (size_t)first_len);
    send_req(&REQ, 16, "");
    assert_int_equal(G.n, 2);
    assert_int_equal(G.raw_len, first_len);
    assert_memory_equal(G.raw, first, (size_t)first_len); /* elapsed_s too: the same bytes */
    assert_int_equal(S->cached, 1);
    assert_int_equal(S->requests, 2);
    assert_non_null(strstr(log_text(), "request id=16 repeated: cached response"));
}

static void test_heartbeat_counters(void **st)
{
    (void)st;
    static unsigned char buf[1 << 16];
    zk_request_t bad = REQ;
    bad.group_sizes[2] = 2;
    send_req(&REQ, 21, "");
    send_req(&REQ, 21, "");
    send_req(&bad, 22, "");
    send_raw(buf, encode(&REQ, 23, "", buf, sizeof buf) - 3);
    S->next_beat = 0; /* due now */
    int before = G.n_status;
    zk_serve_tick(S);
    pump();
    assert_int_equal(G.n_status, before + 1);
    assert_true(G.have_status);
    assert_int_equal(G.status.requests, 3);
    assert_int_equal(G.status.errors, 1);
    assert_int_equal(G.status.undecodable, 1);
    assert_int_equal(G.status.cached, 1);
    assert_true(G.status.p99_latency_s > 0 && G.status.last_latency_s > 0);
    assert_true(G.status.uptime_s >= 0);
    assert_string_equal(G.status.model_name, S->model.name);
    assert_int_equal(strlen(G.status.model_hash), 16);
    /* not due again: no second heartbeat within the second */
    int ms = zk_serve_tick(S);
    pump();
    assert_int_equal(G.n_status, before + 1);
    assert_true(ms > 0 && ms <= 1001);
}

static void test_stop_signal(void **st)
{
    (void)st;
    zk_request_t r = REQ;
    r.max_feval = 100000;
    r.time_limit_s = 3600;
    STOP = SIGTERM; /* as if it came during the request */
    send_req(&r, 31, "");
    assert_int_equal(G.n, 1);
    assert_int_equal(G.last.status, ZK_RESULT_BUDGET);
    assert_string_equal(G.last.status_message, "stopped by SIGTERM");
    assert_int_equal(G.last.fevals, 1); /* stopped at the first evaluation */
    assert_int_equal(G.last.n_groups, 3);
    assert_true(G.last.n_path > 0);
    STOP = SIGINT;
    send_req(&r, 32, "");
    assert_string_equal(G.last.status_message, "stopped by SIGINT");
    assert_non_null(strstr(log_text(), "message=stopped by SIGINT"));
}

/* A request far from converging that runs to its time limit: 16 groups of
 * 15 poses on long entry lines (as tests/check_lcm.sh's slow request). */
static void slow_request(zk_request_t *r, double time_limit)
{
    const double s = 0.7071067811865476;
    zk_model_t m;
    zk_model_nominal(&m);
    zk_request_defaults(r, &m);
    const double start[7] = {2.14, 0, 2.556, 0, s, 0, s};
    const double a[7] = {1.3, -1.0, 1.9, 0, s, -s, 0}, b[7] = {1.0, 1.65, 0.8, 0, s, s, 0};
    r->n_poses = 1 + 16 * 15;
    for (int i = 0; i < r->n_poses; i++) {
        const double *p = i == 0 ? start : ((i - 1) / 15) % 2 == 0 ? a : b;
        memcpy(r->poses[i].p, p, sizeof r->poses[i].p);
        memcpy(r->poses[i].q, p + 3, sizeof r->poses[i].q);
    }
    r->n_groups = r->n_lin = 16;
    for (int g = 0; g < 16; g++) {
        r->group_sizes[g] = 15;
        r->lin_interpolation[g] = 1;
    }
    r->has_seed = 1;
    memset(r->seed, 0, sizeof r->seed);
    r->max_feval = 100000;
    r->interpolation_points = 32;
    r->time_limit_s = time_limit;
    r->has_bounds = 1;
    r->bounds[0] = -1;
    r->bounds[1] = 1;
}

static void test_heartbeat_during_long_request(void **st)
{
    (void)st;
    static zk_request_t r;
    slow_request(&r, 2.2); /* ends by the time limit, past two heartbeats */
    int64_t beats = S->beats;
    int seen = G.n_status;
    send_req(&r, 41, "");
    assert_int_equal(G.n, 1);
    assert_string_equal(G.last.status_message, "time limit reached; best point returned");
    /* the heartbeats went out from within the optimization at 1 Hz */
    assert_true(S->beats - beats >= 2);
    assert_true(G.n_status - seen >= 2);
}

/* Obstacles (SPEC 10) on the wire: the answer's JSON equals the library's
 * in-process (elapsed_s aside), clearance fields included; more than 64
 * obstacles are refused by the layout check naming n_obstacles, a bad
 * weight count and a bad obstacle by the conversion and validation. */
static void with_obstacles(zk_request_t *r)
{
    static const zk_obstacle_t ob[2] = {
        {{2.2, 0, 0.5}, {0.05, 0.05, 0.5}, {1, 0, 0, 0}},        /* the nozzle's stand */
        {{0.7, -1.6, 0.075}, {0.5, 0.6, 0.075}, {1, 0, 0, 0}}};  /* a pallet's base */
    r->n_obstacles = 2;
    memcpy(r->obstacles, ob, sizeof ob);
    r->clearance_margin = 0.01;
    r->weights[ZK_CRIT_CLEARANCE] = 2;
}

static void test_obstacles_over_lcm(void **st)
{
    (void)st;
    zk_request_t r = REQ;
    with_obstacles(&r);
    send_req(&r, 31, "");
    assert_int_equal(G.n, 1);
    zk_model_t m;
    zk_model_nominal(&m);
    zk_request_t r2 = r;
    static zk_workspace_t ws;
    static zk_response_t want, back;
    zk_optimize(&m, &r2, &ws, &want);
    assert_true(want.status >= 0 && want.has_clearance);
    assert_true(G.last.has_clearance && G.last.clearance == want.clearance);
    assert_string_equal(G.last.clearance_link, zk_link_name(want.clearance_link));
    assert_int_equal(zk_lcm_to_response(&G.last, &back), ZK_OK);
    back.elapsed_s = want.elapsed_s;
    char *a = zk_json_response(&back), *b = zk_json_response(&want);
    assert_non_null(a);
    assert_non_null(b);
    assert_string_equal(a, b);
    assert_non_null(strstr(a, "\"clearance_at\":{\"point\":"));
    free(a);
    free(b);
}

static void test_obstacles_refused(void **st)
{
    (void)st;
    static unsigned char buf[1 << 17];
    zk_request_t r = REQ;
    with_obstacles(&r);
    /* 65 obstacles: answered by the layout check, never decoded */
    zednik_optimize_request_t m;
    zk_lcm_from_request(&r, 41, "MY_REPLIES", &m, CFG, CFGP);
    static double rows[ZK_MAX_OBSTACLES + 1][10];
    static double *rowp[ZK_MAX_OBSTACLES + 1];
    for (int i = 0; i <= ZK_MAX_OBSTACLES; i++) {
        memcpy(rows[i], &r.obstacles[i % 2], sizeof rows[i]);
        rowp[i] = rows[i];
    }
    m.n_obstacles = ZK_MAX_OBSTACLES + 1;
    m.obstacles = rowp;
    int n = zednik_optimize_request_t_encode(buf, 0, sizeof buf, &m);
    assert_true(n > 0);
    send_raw(buf, n);
    assert_int_equal(GR.n, 1);
    assert_true(GR.last.request_id == 41);
    assert_int_equal(GR.last.status, ZK_ESIZE);
    assert_string_equal(GR.last.status_message, "n_obstacles: 65 obstacles exceed the maximum 64");
    expect_null_numbers();
    send_raw(buf, n - 1); /* the same, truncated: dropped */
    assert_int_equal(GR.n, 1);
    assert_int_equal(S->undecodable + S->rx_undecodable, 1);
    /* 64, the maximum: decoded and answered */
    m.request_id = 40;
    m.n_obstacles = ZK_MAX_OBSTACLES;
    n = zednik_optimize_request_t_encode(buf, 0, sizeof buf, &m);
    assert_true(n > 0);
    send_raw(buf, n);
    assert_int_equal(GR.n, 2);
    assert_true(GR.last.request_id == 40 && GR.last.status >= 0 && GR.last.has_clearance);
    /* seven weights */
    zk_lcm_from_request(&r, 42, "MY_REPLIES", &m, CFG, CFGP);
    m.n_weights = 7;
    n = zednik_optimize_request_t_encode(buf, 0, sizeof buf, &m);
    assert_true(n > 0);
    send_raw(buf, n);
    assert_int_equal(GR.n, 3);
    assert_int_equal(GR.last.status, ZK_ESIZE);
    assert_non_null(strstr(GR.last.status_message, "criteria_coefficients: n_weights 7"));
    /* five weights: the sixth is the default 1, as in JSON */
    zk_lcm_from_request(&r, 43, "MY_REPLIES", &m, CFG, CFGP);
    m.n_weights = 5;
    zk_request_t back;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_lcm_to_request(&m, &S->model, &back, msg, sizeof msg), ZK_OK);
    assert_true(back.weights[4] == r.weights[4] && back.weights[ZK_CRIT_CLEARANCE] == 1);
    assert_int_equal(back.n_obstacles, 2);
    assert_memory_equal(back.obstacles, r.obstacles, 2 * sizeof r.obstacles[0]);
    assert_true(back.clearance_margin == 0.01);
    /* a flat obstacle, a NaN centre (which JSON cannot carry): validation names them */
    r.obstacles[1].h[2] = 0;
    send_req(&r, 44, "MY_REPLIES");
    assert_int_equal(GR.n, 4);
    assert_true(GR.last.status < 0);
    assert_non_null(strstr(GR.last.status_message, "obstacles[1]"));
    expect_null_numbers();
    with_obstacles(&r);
    r.obstacles[0].c[1] = NAN;
    send_req(&r, 45, "MY_REPLIES");
    assert_int_equal(GR.n, 5);
    assert_int_equal(GR.last.status, ZK_ENONFINITE);
    assert_non_null(strstr(GR.last.status_message, "obstacles[0]"));
    expect_null_numbers();
}

/* A model file like a calibration's output: joint 2 off by 3 mrad. */
static void write_calibrated(const char *path, zk_model_t *m)
{
    zk_model_nominal(m);
    snprintf(m->name, sizeof m->name, "reload test, joint 2 +3 mrad");
    m->joint[2].dtheta = 0.003;
    assert_int_equal(zk_model_validate(m, NULL, 0), ZK_OK);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(zk_tool_model_write(f, m), 0);
    assert_int_equal(fclose(f), 0);
}

static void fresh_status(void)
{
    S->next_beat = 0; /* due now */
    zk_serve_tick(S);
    pump();
    assert_true(G.have_status);
}

static void expect_answer(const zk_model_t *m, const zk_request_t *req)
{
    zk_request_t r = *req;
    static zk_workspace_t ws;
    static zk_response_t want;
    zk_optimize(m, &r, &ws, &want);
    assert_true(want.status >= 0);
    assert_int_equal(G.last.status, want.status);
    assert_int_equal(G.last.fevals, want.fevals);
    for (int g = 0; g < want.n_groups; g++) assert_true(G.last.solutions[g] == want.solutions[g]);
    assert_true(G.last.loss == want.loss);
}

static void test_reload(void **st)
{
    (void)st;
    char path[] = "/tmp/zk_test_zkd_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    static zk_model_t cal, nom;
    write_calibrated(path, &cal);
    zk_model_nominal(&nom);
    /* the start as joints: a calibrated model refuses the nominal start pose */
    static zk_request_t r;
    r = REQ;
    r.start_from_joints = 1;
    send_req(&r, 51, "");
    expect_answer(&nom, &r);
    double before = G.last.loss;
    fresh_status();
    char old_hash[17];
    snprintf(old_hash, sizeof old_hash, "%s", G.status.model_hash);
    assert_string_equal(G.status.version, ZK_VERSION);
    int64_t req0 = S->requests, err0 = S->errors;

    char msg[512];
    assert_int_equal(zk_serve_reload(S, path, msg, sizeof msg), 0);
    char want_hash[17];
    snprintf(want_hash, sizeof want_hash, "%016llx", (unsigned long long)zk_model_hash(&cal));
    assert_string_equal(S->hash, want_hash);
    assert_string_not_equal(want_hash, old_hash);
    assert_non_null(strstr(msg, "model reloaded: 'reload test, joint 2 +3 mrad' hash "));
    assert_non_null(strstr(msg, "serves from request 2"));
    assert_non_null(strstr(log_text(), msg));
    assert_int_equal(S->requests, req0);
    assert_int_equal(S->errors, err0);
    int beats = G.n_status;
    zk_serve_tick(S); /* a heartbeat at once, not within the second */
    pump();
    assert_int_equal(G.n_status, beats + 1);
    assert_string_equal(G.status.model_hash, want_hash);
    assert_string_equal(G.status.model_name, cal.name);
    assert_int_equal(G.status.requests, req0);
    /* the same id again: not the old model's cached answer */
    int64_t cached = S->cached;
    send_req(&r, 51, "");
    assert_int_equal(S->cached, cached);
    expect_answer(&cal, &r);
    assert_true(G.last.loss != before);

    /* a broken file: the old model keeps serving, the log names the file */
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("format = zednik-model-1\nbogus = 1\n", f);
    assert_int_equal(fclose(f), 0);
    req0 = S->requests;
    assert_int_equal(zk_serve_reload(S, path, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "model reload failed, still serving 'reload test, joint 2 +3 mrad'"));
    assert_non_null(strstr(msg, path));
    assert_non_null(strstr(msg, "unknown key 'bogus'"));
    assert_non_null(strstr(log_text(), msg));
    assert_string_equal(S->hash, want_hash);
    assert_int_equal(S->requests, req0);
    send_req(&r, 52, "");
    expect_answer(&cal, &r);
    /* a file gone, standard input: kept too */
    assert_int_equal(unlink(path), 0);
    assert_int_equal(zk_serve_reload(S, path, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, path));
    assert_int_equal(zk_serve_reload(S, "-", msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "standard input"));
    assert_string_equal(S->hash, want_hash);
    /* no --model: the nominal model again */
    assert_int_equal(zk_serve_reload(S, NULL, msg, sizeof msg), 0);
    assert_non_null(strstr(msg, "the nominal model"));
    snprintf(want_hash, sizeof want_hash, "%016llx", (unsigned long long)zk_model_hash(&nom));
    assert_string_equal(S->hash, want_hash);
    assert_string_equal(S->hash, old_hash);
    send_req(&r, 53, "");
    expect_answer(&nom, &r);
    assert_int_equal(S->reloads, 2);
}

/* A reload that reads a half-written file (cut inside its last section), a
 * FIFO (it would block the loop until a writer came) or a file without the
 * hash line: the first two keep the old model at once, the last loads with
 * a warning in the log. */
static void test_reload_cut_fifo(void **st)
{
    (void)st;
    char path[] = "/tmp/zk_test_zkd_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    static zk_model_t cal;
    write_calibrated(path, &cal);
    char msg[512], want_hash[17];
    assert_int_equal(zk_serve_reload(S, path, msg, sizeof msg), 0);
    snprintf(want_hash, sizeof want_hash, "%016llx", (unsigned long long)zk_model_hash(&cal));
    assert_string_equal(S->hash, want_hash);
    /* the cut: `vmax = 4.6` in [joint6], the rest of the file gone */
    size_t len;
    char *text = zk_read_file(path, &len, msg, sizeof msg);
    assert_non_null(text);
    char *at = strstr(strstr(text, "[joint6]"), "vmax = 4.6");
    assert_non_null(at);
    assert_int_equal(truncate(path, (off_t)(at - text) + 10), 0);
    free(text);
    assert_int_equal(zk_serve_reload(S, path, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "model reload failed, still serving"));
    assert_non_null(strstr(msg, "hash: the file states"));
    assert_string_equal(S->hash, want_hash);
    assert_int_equal(unlink(path), 0);
    assert_int_equal(mkfifo(path, 0600), 0);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    alarm(10); /* a blocking open would hang the suite: end it instead */
    assert_int_equal(zk_serve_reload(S, path, msg, sizeof msg), -1);
    alarm(0);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    assert_true((t1.tv_sec - t0.tv_sec) + (t1.tv_nsec - t0.tv_nsec) * 1e-9 < 0.5);
    assert_non_null(strstr(msg, "not a regular file (a FIFO)"));
    assert_string_equal(S->hash, want_hash);
    static zk_request_t r;
    r = REQ;
    r.start_from_joints = 1; /* the calibrated model refuses the nominal start pose */
    send_req(&r, 61, "");
    expect_answer(&cal, &r);
    assert_int_equal(unlink(path), 0);
    /* no hash line: served, and the log warns */
    zk_model_t nom;
    zk_model_nominal(&nom);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(zk_tool_model_write(f, &nom), 0);
    assert_int_equal(fclose(f), 0);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "sed -i /^hash/d %s", path);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(zk_serve_reload(S, path, msg, sizeof msg), 0);
    assert_non_null(strstr(log_text(), "zkd warn: model "));
    assert_non_null(strstr(log_text(), ": no hash line ("));
    assert_int_equal(unlink(path), 0);
}

static int WD;
static void count_watchdog(void *ctx)
{
    assert_ptr_equal(ctx, &WD);
    WD++;
}

static void test_watchdog(void **st)
{
    (void)st;
    S->watchdog = count_watchdog;
    S->watchdog_ctx = &WD;
    S->watchdog_s = 0.25;
    WD = 0;
    /* the loop: due at once, then not before watchdog_s */
    int ms = zk_serve_tick(S);
    assert_int_equal(WD, 1);
    assert_true(ms > 0 && ms <= 251);
    zk_serve_tick(S);
    assert_int_equal(WD, 1);
    /* a 2 s request beats from its progress hook */
    static zk_request_t r;
    slow_request(&r, 2.0);
    send_req(&r, 61, "");
    assert_int_equal(G.n, 1);
    assert_true(WD >= 1 + 6); /* 2 s / 0.25 s, with slack for a loaded machine */
    assert_int_equal(S->watchdog_beats, WD);
}

/* zk status's decoder of heartbeats from the network (lcm_wire.c): a
 * whole packet decodes; a cut one, a string without its NUL, a forged
 * string length or another fingerprint is refused with nothing allocated
 * (the generated decoder leaks on the first and hands back the second
 * unterminated: valgrind runs this test). */
static void test_status_packets(void **st)
{
    (void)st;
    zednik_status_t s = {0};
    s.utime = 1234567;
    s.requests = 3;
    s.model_name = "nominal";
    s.model_hash = "0123456789abcdef";
    s.version = "0.1.0";
    int n = zednik_status_t_encoded_size(&s);
    unsigned char *b = malloc((size_t)n);
    assert_non_null(b);
    assert_int_equal(zednik_status_t_encode(b, 0, n, &s), n);
    zednik_status_t o;
    assert_int_equal(zk_lcm_status_decode(b, (size_t)n, &o), 0);
    assert_int_equal(o.requests, 3);
    assert_string_equal(o.model_hash, "0123456789abcdef");
    assert_string_equal(o.version, "0.1.0");
    zednik_status_t_decode_cleanup(&o);
    for (int len = 0; len < n; len++) /* every cut, the strings' included */
        if (zk_lcm_status_decode(b, (size_t)len, &o) != -1) fail_msg("a packet cut to %d of %d bytes decoded", len, n);
    /* model_hash (after 80 bytes, model_name's 4 + 8) without its NUL */
    size_t at = 80 + 4 + 8 + 4 + 16;
    assert_int_equal(b[at], 0);
    b[at] = 'x';
    assert_int_equal(zk_lcm_status_decode(b, (size_t)n, &o), -1);
    b[at] = 0;
    /* model_name's length forged to 2^31 - 1 */
    b[80] = 0x7f, b[81] = b[82] = b[83] = 0xff;
    assert_int_equal(zk_lcm_status_decode(b, (size_t)n, &o), -1);
    b[80] = b[81] = b[82] = 0, b[83] = 8;
    assert_int_equal(zk_lcm_status_decode(b, (size_t)n, &o), 0);
    zednik_status_t_decode_cleanup(&o);
    b[0] ^= 1; /* another fingerprint */
    assert_int_equal(zk_lcm_status_decode(b, (size_t)n, &o), -1);
    free(b);
}

/* The client's layout check of a response (lcm_client.c uses it before
 * the generated decoder): a whole answer passes and decodes; every cut,
 * an unterminated clearance_link and counts beyond the maxima fail. */
static void test_response_precheck(void **st)
{
    (void)st;
    zednik_optimize_response_t r = {0};
    double sol[1] = {0.25}, lo[1] = {-1}, hi[1] = {1}, q0[7] = {0}, q1[7] = {0}, *path[2] = {q0, q1};
    int16_t pg[2] = {-1, 0}, pp[2] = {0, 1};
    r.request_id = 42;
    r.status_name = "converged";
    r.status_message = "";
    r.n_groups = 1;
    r.solutions = sol, r.interval_lo = lo, r.interval_hi = hi;
    r.n_path = 2;
    r.joint_path = path, r.path_group = pg, r.path_pose = pp;
    r.has_clearance = 1;
    r.clearance_link = "forearm";
    int n = zednik_optimize_response_t_encoded_size(&r);
    unsigned char *b = malloc((size_t)n);
    assert_non_null(b);
    assert_int_equal(zednik_optimize_response_t_encode(b, 0, n, &r), n);
    assert_int_equal(zk_lcm_response_precheck(b, (size_t)n), 0);
    zednik_optimize_response_t o;
    assert_true(zednik_optimize_response_t_decode(b, 0, n, &o) >= 0);
    assert_string_equal(o.clearance_link, "forearm");
    zednik_optimize_response_t_decode_cleanup(&o);
    for (int len = 0; len < n; len++)
        if (zk_lcm_response_precheck(b, (size_t)len) != -1) fail_msg("a response cut to %d of %d bytes passed", len, n);
    b[n - 5] = 'x'; /* clearance_link's NUL */
    assert_int_equal(zk_lcm_response_precheck(b, (size_t)n), -1);
    free(b);
    r.n_groups = ZK_MAX_GROUPS + 1; /* a count beyond the maxima (arrays large enough to encode) */
    double big[ZK_MAX_GROUPS + 1] = {0};
    r.solutions = r.interval_lo = r.interval_hi = big;
    n = zednik_optimize_response_t_encoded_size(&r);
    b = malloc((size_t)n);
    assert_non_null(b);
    assert_int_equal(zednik_optimize_response_t_encode(b, 0, n, &r), n);
    assert_int_equal(zk_lcm_response_precheck(b, (size_t)n), -1);
    free(b);
}


/* The largest request a client can encode (every array at its maximum, a
 * 63-character reply_channel, one-character configuration strings) is
 * exactly ZK_LCM_REQUEST_MAX bytes and passes the layout check; one byte
 * more (a 64-character reply channel) is not a request. */
static void test_request_max_size(void **st)
{
    (void)st;
    static zednik_pose_t poses[ZK_MAX_POSES];
    static int32_t gs[ZK_MAX_GROUPS];
    static int8_t lin[ZK_MAX_GROUPS];
    static char *cfg[ZK_MAX_POSES];
    static double obs[ZK_MAX_OBSTACLES][10];
    static double *obsp[ZK_MAX_OBSTACLES];
    char reply[ZK_LCM_CHANNEL_MAX + 2];
    memset(reply, 'R', sizeof reply);
    reply[ZK_LCM_CHANNEL_MAX] = '\0';
    for (int i = 0; i < ZK_MAX_POSES; i++) cfg[i] = "U";
    for (int i = 0; i < ZK_MAX_OBSTACLES; i++) obsp[i] = obs[i];
    zednik_optimize_request_t m = {.request_id = 7, .n_poses = ZK_MAX_POSES, .n_groups = ZK_MAX_GROUPS,
                                   .n_config = ZK_MAX_POSES, .n_obstacles = ZK_MAX_OBSTACLES,
                                   .reply_channel = reply, .poses = poses, .group_sizes = gs,
                                   .lin_interpolation = lin, .configuration = cfg, .obstacles = obsp};
    int n = zednik_optimize_request_t_encoded_size(&m);
    assert_int_equal(n, ZK_LCM_REQUEST_MAX);
    unsigned char *b = malloc((size_t)n + 1);
    assert_non_null(b);
    assert_int_equal(zednik_optimize_request_t_encode(b, 0, n, &m), n);
    int64_t id = 0;
    char msg[ZK_MSG_MAX];
    assert_true(zk_lcm_request_precheck(b, (size_t)n, &id, msg, sizeof msg) >= 0);
    assert_true(id == 7);
    reply[ZK_LCM_CHANNEL_MAX] = 'R';
    reply[ZK_LCM_CHANNEL_MAX + 1] = '\0';
    assert_int_equal(zednik_optimize_request_t_encoded_size(&m), n + 1);
    assert_int_equal(zednik_optimize_request_t_encode(b, 0, n + 1, &m), n + 1);
    assert_int_equal(zk_lcm_request_precheck(b, (size_t)n + 1, &id, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "longer than the largest request (21388 bytes)"));
    free(b);
}

/* SPEC 13's fields on the wire: time_model and accel_factor travel; a
 * packet of the type before them is refused naming its fingerprint. */
static void test_time_model_wire(void **st)
{
    (void)st;
    static unsigned char b[1 << 16];
    zk_request_t r = REQ;
    r.time_model = ZK_TIME_ACCEL;
    r.accel_factor = 2.5;
    int n = encode(&r, 61, "", b, sizeof b);
    int64_t id = 0;
    char msg[ZK_MSG_MAX];
    assert_int_equal(zk_lcm_request_precheck(b, (size_t)n, &id, msg, sizeof msg), 0);
    zednik_optimize_request_t m;
    assert_true(zednik_optimize_request_t_decode(b, 0, n, &m) >= 0);
    static zk_request_t back;
    zk_model_t nom;
    zk_model_nominal(&nom);
    assert_int_equal(zk_lcm_to_request(&m, &nom, &back, msg, sizeof msg), ZK_OK);
    zednik_optimize_request_t_decode_cleanup(&m);
    assert_int_equal(back.time_model, ZK_TIME_ACCEL);
    assert_true(back.accel_factor == 2.5);
    /* the old layout: 9 bytes shorter, the old fingerprint */
    for (int i = 0; i < 8; i++) b[i] = (unsigned char)(ZK_LCM_REQUEST_FP_BEFORE_TIME_MODEL >> (56 - 8 * i));
    assert_int_equal(zk_lcm_request_precheck(b, (size_t)n - 9, &id, msg, sizeof msg), -1);
    assert_string_equal(msg, "fingerprint 0x7c9f35ed944a3990 is zednik.optimize_request_t before time_model "
                             "(SPEC 13): regenerate the client's types from lcmtypes/");
    /* cut inside the new fields: undecodable */
    n = encode(&r, 62, "", b, sizeof b);
    assert_int_equal(zk_lcm_request_precheck(b, (size_t)n - 4, &id, msg, sizeof msg), -1);
}

/* A packet longer than any request is dropped by the receive side before
 * a byte of it is kept: counted undecodable, the queue stays empty. */
static void test_too_long_not_kept(void **st)
{
    (void)st;
    size_t n = (size_t)1 << 20;
    unsigned char *b = calloc(1, n);
    assert_non_null(b);
    static unsigned char req[1 << 16];
    int len = encode(&REQ, 41, "", req, sizeof req);
    memcpy(b, req, (size_t)len); /* a valid request's head: only its length is wrong */
    assert_int_equal(lcm_publish(L, ZK_CHANNEL_REQUEST, b, (unsigned)n), 0);
    while (lcm_handle_timeout(L, 20) > 0) {}
    int queued;
    size_t peak;
    zk_rxq_stats(&S->q, &queued, NULL, &peak, NULL, NULL);
    assert_int_equal(queued, 0);
    assert_int_equal(peak, 0);
    assert_int_equal(S->rx_undecodable, 1);
    assert_non_null(strstr(log_text(), "undecodable packet (1048576 bytes): packet of 1048576 bytes is longer"));
    free(b);
    pump();
    assert_int_equal(G.n, 0);
    send_req(&REQ, 42, "");
    assert_int_equal(G.n, 1);
}

/* While the serving side is busy (here: not draining), requests beyond the
 * queue's 1 MiB are dropped and counted, each logged with its id (up to 10
 * lines a second, the rest summed at the next heartbeat); those queued are
 * answered exactly once, and the heartbeat's dropped says how many were
 * not. */
static void test_queue_full_dropped(void **st)
{
    (void)st;
    static unsigned char req[1 << 16];
    int len = encode(&REQ, 1, "", req, sizeof req);
    int fit = (int)(ZK_SERVE_QUEUE_BYTES / ZK_RXQ_ENTRY(len));
    int sent = fit + 25;
    for (int i = 0; i < sent; i++) {
        encode(&REQ, 1000 + i, "", req, sizeof req);
        assert_int_equal(lcm_publish(L, ZK_CHANNEL_REQUEST, req, (unsigned)len), 0);
        while (lcm_handle_timeout(L, 0) > 0) {} /* the receive side only */
    }
    int queued;
    size_t used, peak;
    zk_rxq_stats(&S->q, &queued, &used, &peak, NULL, NULL);
    assert_int_equal(queued, fit);
    assert_true(peak <= ZK_SERVE_QUEUE_BYTES);
    assert_int_equal(S->rx_dropped, sent - fit);
    assert_int_equal(S->rx_undecodable, 0);
    char want[96];
    snprintf(want, sizeof want, "request id=%d dropped unanswered (%d bytes): the receive queue is full", 1000 + fit,
             len);
    const char *lt = log_text();
    assert_non_null(strstr(lt, want));
    /* 10 lines in a second, unless this ran longer (valgrind) */
    int logged = 0;
    for (const char *p = lt; (p = strstr(p, "dropped unanswered")); p++) logged++;
    int64_t unlogged = S->rx_unlogged;
    assert_true(logged >= 10);
    assert_int_equal(logged + unlogged, sent - fit);
    pump();
    assert_int_equal(G.n, fit);
    assert_int_equal(S->requests, fit);
    assert_true(G.last.request_id == 1000 + fit - 1);
    S->next_beat = 0; /* the next tick publishes */
    zk_serve_tick(S);
    pump();
    assert_true(G.have_status);
    assert_int_equal(G.status.dropped, sent - fit);
    assert_int_equal(G.status.requests, fit);
    snprintf(want, sizeof want, "%lld more packets dropped", (long long)unlogged);
    assert_non_null(strstr(log_text(), want));
    assert_int_equal(S->rx_unlogged, 0);
    /* a retry of a dropped id is answered once there is room */
    encode(&REQ, 1000 + fit + 3, "", req, sizeof req);
    send_raw(req, len);
    assert_int_equal(G.n, fit + 1);
    assert_true(G.last.request_id == 1000 + fit + 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_valid_request, setup, teardown),
        cmocka_unit_test_setup_teardown(test_invalid_request, setup, teardown),
        cmocka_unit_test_setup_teardown(test_error_answers_null, setup, teardown),
        cmocka_unit_test_setup_teardown(test_malformed_dropped, setup, teardown),
        cmocka_unit_test_setup_teardown(test_zero_groups, setup, teardown),
        cmocka_unit_test_setup_teardown(test_repeated_id_cached, setup, teardown),
        cmocka_unit_test_setup_teardown(test_heartbeat_counters, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stop_signal, setup, teardown),
        cmocka_unit_test_setup_teardown(test_heartbeat_during_long_request, setup, teardown),
        cmocka_unit_test_setup_teardown(test_obstacles_over_lcm, setup, teardown),
        cmocka_unit_test_setup_teardown(test_obstacles_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_reload, setup, teardown),
        cmocka_unit_test_setup_teardown(test_reload_cut_fifo, setup, teardown),
        cmocka_unit_test_setup_teardown(test_watchdog, setup, teardown),
        cmocka_unit_test_setup_teardown(test_too_long_not_kept, setup, teardown),
        cmocka_unit_test_setup_teardown(test_queue_full_dropped, setup, teardown),
        cmocka_unit_test(test_request_max_size),
        cmocka_unit_test(test_time_model_wire),
        cmocka_unit_test(test_status_packets),
        cmocka_unit_test(test_response_precheck),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
